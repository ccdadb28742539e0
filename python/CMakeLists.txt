# The Python module `ermcsi` (pybind11): a package directory holding __init__.py and the compiled
# ermcsi._ermcsi, laid out identically in the build tree (build/python/ermcsi, for PYTHONPATH)
# and under the install prefix (ERMCSI_PYTHON_INSTALL_DIR/ermcsi).
set(ERMCSI_PYTHON_INSTALL_DIR
    "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
    CACHE STRING "Where `cmake --install` puts the ermcsi Python package, relative to the prefix")

# NO_EXTRAS: no link-time optimisation of the whole library into the module (minutes on a loaded
# machine, and the stage libraries are not LTO objects anyway); symbols hidden as pybind11 asks.
pybind11_add_module(ermcsi_python MODULE NO_EXTRAS
  src/module.cpp src/bind_design.cpp src/bind_verify.cpp src/bind_sim.cpp src/bind_tune.cpp)
target_link_libraries(ermcsi_python PRIVATE ermcsi)
set_target_properties(ermcsi_python PROPERTIES
  OUTPUT_NAME _ermcsi
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/ermcsi
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
if(BUILD_SHARED_LIBS)
  # The installed module finds the shared stage libraries in the prefix's library directory.
  file(RELATIVE_PATH ermcsi_py_to_lib ${CMAKE_INSTALL_PREFIX}/${ERMCSI_PYTHON_INSTALL_DIR}/ermcsi
       ${CMAKE_INSTALL_FULL_LIBDIR})
  set_target_properties(ermcsi_python PROPERTIES INSTALL_RPATH "$ORIGIN/${ermcsi_py_to_lib}")
endif()
# __init__.py next to the module in the build tree (configure_file copies it again whenever it
# changes).
configure_file(ermcsi/__init__.py ${PROJECT_BINARY_DIR}/python/ermcsi/__init__.py COPYONLY)

install(TARGETS ermcsi_python LIBRARY DESTINATION ${ERMCSI_PYTHON_INSTALL_DIR}/ermcsi)
install(FILES ermcsi/__init__.py DESTINATION ${ERMCSI_PYTHON_INSTALL_DIR}/ermcsi)
