include(Catch)

# Tests tagged [long] are skipped where time is short (the sanitizer build in CI).
option(ERMCSI_SKIP_LONG_TESTS "Do not register Catch2 tests tagged [long] with ctest" OFF)
set(ermcsi_test_spec "")
if(ERMCSI_SKIP_LONG_TESTS)
  set(ermcsi_test_spec TEST_SPEC "~[long]")
endif()

# One test executable per stage: tests/<stage>/*.cpp linked against that stage only, so a stage's
# tests build even while a later stage is broken. CLI end-to-end tests live in tests/cli.
# catch_discover_tests passes test names through CMake lists: a ';' or an unbalanced '[' in a
# name silently merges the following tests into one entry that runs nothing. Refuse such names.
function(ermcsi_check_test_names sources)
  foreach(src IN LISTS sources)
    file(READ ${src} content)
    if(content MATCHES "TEST_CASE\\(\"[^\"]*;")
      message(FATAL_ERROR "${src}: a test name contains ';' (ctest would merge tests)")
    endif()
    # ctest runs each test as `test_<stage> "<name>"`; Catch2 reads a name starting with '-' as
    # an option and fails.
    if(content MATCHES "TEST_CASE\\(\"-")
      message(FATAL_ERROR "${src}: a test name starts with '-' (Catch2 would read it as an option)")
    endif()
    file(STRINGS ${src} lines REGEX "TEST_CASE\\(\"")
    foreach(line IN LISTS lines)
      string(REGEX MATCH "TEST_CASE\\(\"[^\"]*" name "${line}")
      string(REGEX REPLACE "[^[]" "" open "${name}")
      string(REGEX REPLACE "[^]]" "" close "${name}")
      string(LENGTH "${open}" n_open)
      string(LENGTH "${close}" n_close)
      if(NOT n_open EQUAL n_close)
        message(FATAL_ERROR "${src}: test name with unbalanced '[' (ctest would merge tests): ${name}")
      endif()
    endforeach()
  endforeach()
endfunction()

function(ermcsi_stage_tests stage)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/*.cpp)
  if(NOT sources)
    return()
  endif()
  ermcsi_check_test_names("${sources}")
  add_executable(test_${stage} ${sources})
  target_link_libraries(test_${stage} PRIVATE ermcsi_${stage} Catch2::Catch2WithMain)
  # src/ too: some tests check internal kernels (the N_Vector and linear-solver back ends).
  target_include_directories(test_${stage} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                                   ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(test_${stage} PRIVATE
    ERMCSI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ERMCSI_TOOLS_DIR="${PROJECT_BINARY_DIR}/tools")
  catch_discover_tests(test_${stage} ${ermcsi_test_spec} TEST_PREFIX "${stage}: "
                       PROPERTIES LABELS ${stage})
endfunction()

foreach(stage IN LISTS ERMCSI_STAGES ITEMS cli)
  ermcsi_stage_tests(${stage})
endforeach()
# The MAT-file tests write variables of classes ermcsi never writes with matio's C API.
if(TARGET test_core)
  target_link_libraries(test_core PRIVATE PkgConfig::matio)
endif()
# The CLI tests drive the real executables, so those must be built first.
if(TARGET test_cli)
  target_link_libraries(test_cli PRIVATE ermcsi)
  foreach(tool ermcsi-design ermcsi-verify ermcsi-tune)
    if(TARGET ${tool})
      add_dependencies(test_cli ${tool})
    endif()
  endforeach()
endif()

add_subdirectory(bad_input)
add_subdirectory(install)

# The campaign under mpirun (2 ranks on loopback) gives the single-process bytes.
if(ERMCSI_WITH_MPI AND MPIEXEC_EXECUTABLE AND TARGET ermcsi-tune)
  add_test(NAME "campaign: 2 MPI ranks give the single-process JSON"
           COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:ermcsi-tune> -DMPIEXEC=${MPIEXEC_EXECUTABLE}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/mpi-campaign
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/mpi/compare_mpi_campaign.cmake)
  set_tests_properties("campaign: 2 MPI ranks give the single-process JSON" PROPERTIES
                       LABELS campaign TIMEOUT 300
                       # Open MPI's own allocations at MPI_Init are not freed by design; LSan
                       # (the sanitizer build) would report them. Our code's leaks are checked by
                       # every other campaign test.
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()

# The Python module from the build tree: each tests/python/test_*.py is one ctest running
# Python's unittest with PYTHONPATH at build/python (where ermcsi/__init__.py and the compiled
# ermcsi/_ermcsi*.so are).
if(TARGET ermcsi_python)
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(test_file IN LISTS python_tests)
    get_filename_component(test_module ${test_file} NAME_WE)
    add_test(NAME "python: ${test_module}"
             COMMAND ${Python_EXECUTABLE} -m unittest -v ${test_module}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties("python: ${test_module}" PROPERTIES
      LABELS python TIMEOUT 600
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;ERMCSI_SOURCE_DIR=${PROJECT_SOURCE_DIR};ERMCSI_TOOLS_DIR=${PROJECT_BINARY_DIR}/tools")
  endforeach()
endif()

# bench/scipy_reference.py times SciPy's LSODA on a NumPy port of the paper closed loop; the
# port must keep modelling what the simulator does. θ over 2 s of paper-normal type 2 (4
# reference edges, saturated starts) agrees to ~1e-7 rad (both solvers' error); the bound 1e-6
# rad is 10x that, while a modelling slip (a parameter off by 1 %, a filter state mis-scaled)
# moves θ by 1e-3 or more. Needs Debian's python3-scipy; without it the script exits 77: skipped.
if(EXISTS /usr/bin/python3 AND TARGET ermcsi-tune AND TARGET ermcsi-design)
  set(scipy_reference_test "bench: scipy_reference.py's NumPy closed loop agrees with the simulator")
  add_test(NAME "${scipy_reference_test}"
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/bench/scipy_reference.py --validate-only
                   --duration 2 --bound 1e-6 --tune $<TARGET_FILE:ermcsi-tune>
                   --design-tool $<TARGET_FILE:ermcsi-design>)
  set_tests_properties("${scipy_reference_test}" PROPERTIES SKIP_RETURN_CODE 77 LABELS bench
                       TIMEOUT 300)
endif()
