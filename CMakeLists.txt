cmake_minimum_required(VERSION 3.20)
project(ermcsi VERSION 0.2.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Built as a subproject (add_subdirectory / FetchContent), tests and benchmarks default to off.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(ermcsi_top_level ON)
else()
  set(ermcsi_top_level OFF)
endif()

option(BUILD_SHARED_LIBS "Build the stage libraries as shared libraries (default: static)" OFF)
option(ERMCSI_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ERMCSI_BUILD_TESTS "Build the Catch2 test suite" ${ermcsi_top_level})
option(ERMCSI_BUILD_BENCH "Build the Google Benchmark targets" ${ermcsi_top_level})
option(ERMCSI_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(ERMCSI_WERROR "Treat warnings as errors" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Warnings are options of our own targets (ermcsi_target_warnings, applied to every target this
# project defines at the end of this file), not of the directory: they never reach a consumer of
# the installed package nor code built next to ermcsi in a parent project.
set(ERMCSI_WARNING_OPTIONS -Wall -Wextra -Wpedantic)
if(ERMCSI_WERROR)
  list(APPEND ERMCSI_WARNING_OPTIONS -Werror)
endif()
function(ermcsi_target_warnings target)
  target_compile_options(${target} PRIVATE ${ERMCSI_WARNING_OPTIONS})
endfunction()

# Sanitizers and fuzzing instrumentation stay build-wide on purpose: they are a mode of the whole
# build (every object, tests and Catch2's main included, must be instrumented alike), chosen by
# tools/configure-asan.sh, never a property of one target.
# The fuzz build is also the sanitizer build (same flags), so CI compiles the library twice, not
# three times: once with gcc for the release tests, once with clang for sanitizers and fuzzing.
if(ERMCSI_SANITIZE OR ERMCSI_FUZZ)
  set(ERMCSI_SANITIZER_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer
                             -fno-sanitize-recover=undefined)
  add_compile_options(${ERMCSI_SANITIZER_FLAGS})
  add_link_options(-fsanitize=address,undefined)
endif()

if(ERMCSI_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ERMCSI_FUZZ needs clang: configure with CXX=clang++-14")
  endif()
  # Coverage instrumentation for libFuzzer on all our code; the fuzz mains add -fsanitize=fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Shared tools find the shared stage libraries next to them after installation.
if(BUILD_SHARED_LIBS)
  file(RELATIVE_PATH ermcsi_bin_to_lib ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
  set(CMAKE_INSTALL_RPATH "$ORIGIN/${ermcsi_bin_to_lib}")
endif()

# The public dependencies; cmake/ermcsiConfig.cmake.in repeats them with find_dependency.
find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(fmt REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)   # the tools only
find_package(tomlplusplus REQUIRED CONFIG)
find_package(nlohmann_json REQUIRED CONFIG)
# 6.4 or later 6.x: the simulator uses names SUNDIALS 7.0 removed (realtype, booleantype, ...).
# CVODE compiled at -O2 from Debian's source package when fetched, else the system's libsundials.
include(cmake/ermcsiSundials.cmake)
find_package(NLopt REQUIRED CONFIG)
find_package(Ceres REQUIRED CONFIG)
find_package(urdfdom REQUIRED CONFIG)     # URDF parsing (robot stage, private)
find_package(orocos_kdl REQUIRED CONFIG)  # rigid-body dynamics of URDF chains (robot stage, private)
include(cmake/ermcsiOrocosKDL.cmake)      # gives orocos_kdl's bare library name a target
# Open MPI for distributed campaigns (libopenmpi-dev): on when found; a plain start is one rank.
# Only MPI's C API is used, from C++ (the deprecated C++ bindings are skipped).
set(MPI_CXX_SKIP_MPICXX TRUE)
find_package(MPI QUIET COMPONENTS CXX)
option(ERMCSI_WITH_MPI "Distribute campaigns over MPI ranks (needs an MPI library)" ${MPI_CXX_FOUND})
if(ERMCSI_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()
# MATLAB MAT-files (core stage, private); Debian's libmatio ships only a pkg-config file.
find_package(PkgConfig REQUIRED)
pkg_check_modules(matio REQUIRED IMPORTED_TARGET matio)
# LAPACK's real Schur form for the larger Lyapunov solves (design stage, private); optional.
include(cmake/ermcsiLapack.cmake)

# ermcsi/version.h: the version, and the commit at configure time ("unknown" outside git).
set(ERMCSI_GIT_COMMIT "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${PROJECT_SOURCE_DIR} rev-parse --short=12 HEAD
                  OUTPUT_VARIABLE ermcsi_git_out RESULT_VARIABLE ermcsi_git_rc
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(ermcsi_git_rc EQUAL 0 AND ermcsi_git_out MATCHES "^[0-9a-f]+$")
    set(ERMCSI_GIT_COMMIT ${ermcsi_git_out})
  endif()
endif()
configure_file(include/ermcsi/version.h.in ${PROJECT_BINARY_DIR}/include/ermcsi/version.h @ONLY)

# The library is split into one library per pipeline stage; each links only the stages before
# it, so the one-way dependency order of the architecture is enforced by the linker.
add_subdirectory(src)
add_subdirectory(tools)

# The Python module (python/): on by default when pybind11, the Python development files and a
# python3 with numpy are found (cmake/ermcsiFindPython.cmake). Off in the sanitizer and fuzz
# builds: an instrumented module cannot be loaded into an uninstrumented python3.
set(ermcsi_python_default OFF)
if(NOT ERMCSI_SANITIZE AND NOT ERMCSI_FUZZ)
  include(cmake/ermcsiFindPython.cmake)
  set(ermcsi_python_default ${ermcsi_python_usable})
endif()
option(ERMCSI_WITH_PYTHON "Build the ermcsi Python module (pybind11)" ${ermcsi_python_default})
if(ERMCSI_WITH_PYTHON)
  find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 REQUIRED CONFIG)
  add_subdirectory(python)
endif()

if(ERMCSI_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(ERMCSI_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 REQUIRED CONFIG)
  add_subdirectory(tests)
endif()
if(ERMCSI_BUILD_BENCH)
  find_package(benchmark REQUIRED CONFIG)
  add_subdirectory(bench)
endif()

# ---------------------------------------------------------------------------------- install
# Headers, the stage libraries and ermcsi::ermcsi (exported as ermcsi::<stage>), the tools
# (tools/CMakeLists.txt) and the package files, so that another project can say
#   find_package(ermcsi 0.2 REQUIRED)  and  target_link_libraries(app PRIVATE ermcsi::ermcsi)
set(ERMCSI_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/ermcsi)
install(DIRECTORY include/ermcsi DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_BINARY_DIR}/include/ermcsi/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ermcsi)
set(ermcsi_export_targets ermcsi)
foreach(stage IN LISTS ERMCSI_STAGES)
  list(APPEND ermcsi_export_targets ermcsi_${stage})
endforeach()
install(TARGETS ${ermcsi_export_targets} EXPORT ermcsiTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT ermcsiTargets NAMESPACE ermcsi:: DESTINATION ${ERMCSI_INSTALL_CMAKEDIR})
# While the major version is 0, a minor release may change the API (0.2 changed the meaning of
# JointModelSpec::coeffs), so find_package(ermcsi 0.2) must not accept 0.3; from 1.0 on, the
# usual semantic-versioning promise applies.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(ermcsi_compatibility SameMinorVersion)
else()
  set(ermcsi_compatibility SameMajorVersion)
endif()
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ermcsiConfigVersion.cmake
                                 COMPATIBILITY ${ermcsi_compatibility})
# Static stage libraries pass their private dependencies (urdfdom, orocos_kdl of the robot
# stage) on to the consumer's link, so the package file finds those too when BUILD_SHARED_LIBS
# is off.
configure_package_config_file(cmake/ermcsiConfig.cmake.in ${PROJECT_BINARY_DIR}/ermcsiConfig.cmake
                              INSTALL_DESTINATION ${ERMCSI_INSTALL_CMAKEDIR})
install(FILES ${PROJECT_BINARY_DIR}/ermcsiConfig.cmake
              ${PROJECT_BINARY_DIR}/ermcsiConfigVersion.cmake
              cmake/ermcsiOrocosKDL.cmake
        DESTINATION ${ERMCSI_INSTALL_CMAKEDIR})
# The shipped robot models, for the installed tools (--robot PREFIX/share/ermcsi/robots/...).
install(DIRECTORY robots/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ermcsi/robots)

# ----------------------------------------------------------------------------- warnings
# -Wall -Wextra -Wpedantic (and -Werror with ERMCSI_WERROR) on every target this project builds,
# found by walking our directories, so that a new target cannot be forgotten.
function(ermcsi_warnings_in_directory dir)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(target IN LISTS targets)
    get_target_property(type ${target} TYPE)
    get_target_property(third_party ${target} ERMCSI_THIRD_PARTY)
    if(third_party)
      continue()  # compiled from another project's sources (cmake/ermcsiSundials.cmake)
    endif()
    if(type MATCHES "^(EXECUTABLE|STATIC_LIBRARY|SHARED_LIBRARY|MODULE_LIBRARY|OBJECT_LIBRARY)$")
      ermcsi_target_warnings(${target})
    endif()
  endforeach()
  get_property(subdirectories DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(subdirectory IN LISTS subdirectories)
    ermcsi_warnings_in_directory(${subdirectory})
  endforeach()
endfunction()
ermcsi_warnings_in_directory(${PROJECT_SOURCE_DIR})
