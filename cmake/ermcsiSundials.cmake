# CVODE for the simulator. Debian's libsundials 6.4.1 is compiled without optimisation (its
# debian/rules passes -DCMAKE_C_FLAGS=-fcommon, which replaces the packaging's -O2), and CVODE's
# step logic then costs about a third of a paper run. When Debian's own source package of the
# same version has been fetched (tools/setup.sh does `apt-get source sundials` into .deps/), the
# parts we use (CVODE, the serial N_Vector, the dense SUNMatrix and SUNLinearSolver, the Newton
# and fixed-point nonlinear solvers and the generic layer) are compiled here at -O2 into the
# sim stage; otherwise the system's shared libraries are linked, as before.
#
# The headers are always the system package's (libsundials-dev), whose sundials_config.h records
# the configuration those sources need (double precision, 64-bit index, no logging or profiling);
# the sources are used only when their version equals the headers', so declarations and
# definitions cannot disagree.
#
# Result: ERMCSI_SUNDIALS_LIBS (what the sim stage links) and ERMCSI_SUNDIALS_ROUTE
# ("bundled" or "system").

find_package(SUNDIALS 6.4...<7 REQUIRED CONFIG)

set(ERMCSI_SUNDIALS_SOURCE "" CACHE PATH
    "Debian's SUNDIALS source tree to compile CVODE from at -O2 (empty: the newest .deps/sundials-* \
if any; OFF: always link the system's libsundials)")

set(ermcsi_sundials_src "${ERMCSI_SUNDIALS_SOURCE}")
if(ermcsi_sundials_src STREQUAL "")
  file(GLOB ermcsi_sundials_candidates LIST_DIRECTORIES true
       "${PROJECT_SOURCE_DIR}/.deps/sundials-*")
  list(FILTER ermcsi_sundials_candidates INCLUDE REGEX "/sundials-[0-9][^/]*$")
  list(SORT ermcsi_sundials_candidates COMPARE NATURAL ORDER DESCENDING)
  foreach(candidate IN LISTS ermcsi_sundials_candidates)
    if(IS_DIRECTORY "${candidate}" AND EXISTS "${candidate}/src/cvode/cvode.c")
      set(ermcsi_sundials_src "${candidate}")
      break()
    endif()
  endforeach()
elseif(ermcsi_sundials_src MATCHES "^(OFF|NO|FALSE|0)$")
  set(ermcsi_sundials_src "")
endif()

set(ERMCSI_SUNDIALS_ROUTE system)
if(ermcsi_sundials_src)
  set(ermcsi_sundials_version "")
  if(EXISTS "${ermcsi_sundials_src}/CMakeLists.txt")
    file(STRINGS "${ermcsi_sundials_src}/CMakeLists.txt" ermcsi_sundials_version_lines
         REGEX "^set\\(PACKAGE_VERSION_(MAJOR|MINOR|PATCH) ")
    foreach(line IN LISTS ermcsi_sundials_version_lines)
      string(REGEX REPLACE "^set\\(PACKAGE_VERSION_[A-Z]+ \"([0-9]+)\"\\).*" "\\1" part "${line}")
      list(APPEND ermcsi_sundials_version ${part})
    endforeach()
    list(JOIN ermcsi_sundials_version "." ermcsi_sundials_version)
  endif()
  if(NOT ermcsi_sundials_version VERSION_EQUAL SUNDIALS_VERSION)
    message(WARNING "SUNDIALS source ${ermcsi_sundials_src} is version "
            "'${ermcsi_sundials_version}', the headers are ${SUNDIALS_VERSION}: "
            "linking the system's libsundials instead")
  else()
    set(ERMCSI_SUNDIALS_ROUTE bundled)
  endif()
endif()

if(ERMCSI_SUNDIALS_ROUTE STREQUAL "bundled")
  enable_language(C)
  set(s "${ermcsi_sundials_src}/src")
  add_library(ermcsi_cvode OBJECT
    ${s}/cvode/cvode.c ${s}/cvode/cvode_io.c ${s}/cvode/cvode_ls.c ${s}/cvode/cvode_nls.c
    ${s}/cvode/cvode_proj.c
    ${s}/sundials/sundials_band.c ${s}/sundials/sundials_context.c
    ${s}/sundials/sundials_dense.c ${s}/sundials/sundials_direct.c
    ${s}/sundials/sundials_iterative.c ${s}/sundials/sundials_linearsolver.c
    ${s}/sundials/sundials_logger.c ${s}/sundials/sundials_math.c
    ${s}/sundials/sundials_matrix.c ${s}/sundials/sundials_memory.c
    ${s}/sundials/sundials_nonlinearsolver.c ${s}/sundials/sundials_nvector.c
    ${s}/sundials/sundials_nvector_senswrapper.c ${s}/sundials/sundials_version.c
    ${s}/sunmemory/system/sundials_system_memory.c
    ${s}/nvector/serial/nvector_serial.c
    ${s}/sunmatrix/dense/sunmatrix_dense.c ${s}/sunmatrix/band/sunmatrix_band.c
    ${s}/sunlinsol/dense/sunlinsol_dense.c
    ${s}/sunnonlinsol/newton/sunnonlinsol_newton.c
    ${s}/sunnonlinsol/fixedpoint/sunnonlinsol_fixedpoint.c)
  unset(s)
  # The system headers come first, then the private headers of the source tree; its public
  # include/ only after the system's (-idirafter), for the one header Debian does not ship
  # (sundials_nvector_senswrapper.h, used inside the nonlinear solvers).
  get_target_property(ermcsi_sundials_inc SUNDIALS::cvode_shared INTERFACE_INCLUDE_DIRECTORIES)
  target_include_directories(ermcsi_cvode PRIVATE ${ermcsi_sundials_inc}
    ${ermcsi_sundials_src}/src/sundials ${ermcsi_sundials_src}/src/cvode)
  target_compile_options(ermcsi_cvode PRIVATE "SHELL:-idirafter ${ermcsi_sundials_src}/include")
  target_compile_definitions(ermcsi_cvode PRIVATE sundials_generic_EXPORTS)
  set_target_properties(ermcsi_cvode PROPERTIES POSITION_INDEPENDENT_CODE ON C_STANDARD 99
                        ERMCSI_THIRD_PARTY ON)
  # -O2 as Debian's packaging intends (the sanitizer build keeps its own -O1); -w: third-party
  # code, whose warnings are not ours to fix. No -ffast-math: the results must stay IEEE.
  if(NOT ERMCSI_SANITIZE AND NOT ERMCSI_FUZZ)
    target_compile_options(ermcsi_cvode PRIVATE -O2)
  else()
    # AddressSanitizer stays on (it sees our misuse of CVODE's vectors and matrices); UBSan is
    # off for SUNDIALS' own code, as it was for the (uninstrumented) system library.
    target_compile_options(ermcsi_cvode PRIVATE -fno-sanitize=undefined)
  endif()
  target_compile_options(ermcsi_cvode PRIVATE -w)
  # Folded into the sim stage as objects, so neither the installed package nor the Python
  # module needs a SUNDIALS library; the headers stay those of libsundials-dev.
  add_library(ermcsi_sundials_headers INTERFACE)
  target_include_directories(ermcsi_sundials_headers INTERFACE ${ermcsi_sundials_inc})
  set(ERMCSI_SUNDIALS_LIBS $<BUILD_INTERFACE:ermcsi_sundials_headers>)
  if(ERMCSI_SANITIZE OR ERMCSI_FUZZ)
    message(STATUS "CVODE: compiled with the sanitizer flags from ${ermcsi_sundials_src}")
  else()
    message(STATUS "CVODE: compiled at -O2 from ${ermcsi_sundials_src}")
  endif()
else()
  set(ERMCSI_SUNDIALS_LIBS SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
                           SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared)
  message(STATUS "CVODE: the system's libsundials ${SUNDIALS_VERSION} (no source tree in .deps/)")
endif()
