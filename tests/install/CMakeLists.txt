# The installed package as another project sees it: install this build into a fresh prefix, check
# what was installed, then configure, build and run examples/consumer against that prefix
# (find_package(ermcsi 0.2 REQUIRED), ermcsi::ermcsi). See run_install_test.cmake.
set(consumer_cxx_flags "")
set(consumer_linker_flags "")
if(ERMCSI_SANITIZE OR ERMCSI_FUZZ)
  # The installed libraries are instrumented; their consumer must link the sanitizer runtime.
  string(JOIN " " consumer_cxx_flags ${ERMCSI_SANITIZER_FLAGS})
  set(consumer_linker_flags "-fsanitize=address,undefined")
endif()
# The consumer is compiled as this build was (e.g. -O1 -g1 in the sanitizer build).
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type_upper)
set(consumer_config_flags "${CMAKE_CXX_FLAGS_${build_type_upper}}")
add_test(NAME "install: examples/consumer builds and runs against the installed package"
  COMMAND ${CMAKE_COMMAND}
    -DERMCSI_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DERMCSI_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DERMCSI_VERSION=${PROJECT_VERSION}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}
    -DINCLUDEDIR=${CMAKE_INSTALL_INCLUDEDIR}
    -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
    -DBINDIR=${CMAKE_INSTALL_BINDIR}
    -DDATADIR=${CMAKE_INSTALL_DATADIR}
    -DCONSUMER_SOURCE_DIR=${PROJECT_SOURCE_DIR}/examples/consumer
    -DGENERATOR=${CMAKE_GENERATOR}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    -DCXX_FLAGS=${consumer_cxx_flags}
    -DCXX_FLAGS_CONFIG=${consumer_config_flags}
    -DLINKER_FLAGS=${consumer_linker_flags}
    -DSHARED_LIBS=${BUILD_SHARED_LIBS}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_install_test.cmake)
set_tests_properties("install: examples/consumer builds and runs against the installed package"
                     PROPERTIES LABELS install TIMEOUT 900)

# The Python module as installed: `import ermcsi` from PREFIX/ERMCSI_PYTHON_INSTALL_DIR.
if(TARGET ermcsi_python)
  add_test(NAME "install: import ermcsi from the installed prefix"
    COMMAND ${CMAKE_COMMAND}
      -DERMCSI_BUILD_DIR=${PROJECT_BINARY_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}
      -DPYTHON_INSTALL_DIR=${ERMCSI_PYTHON_INSTALL_DIR}
      -DPYTHON_EXECUTABLE=${Python_EXECUTABLE}
      -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_python_install_test.cmake)
  set_tests_properties("install: import ermcsi from the installed prefix"
                       PROPERTIES LABELS "install;python" TIMEOUT 600)
endif()
