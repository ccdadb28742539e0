# LAPACK for the Lyapunov solver's larger orders (src/design/lapack_schur.cpp): the real Schur
# form from dgehrd + dorghr + dhseqr, about 25 % faster than Eigen's RealSchur at n = 60 (Debian's
# reference LAPACK 3.11). Without LAPACK the solver uses Eigen's Schur form at every order, with
# the same results to rounding.
#
# Result: ERMCSI_LAPACK_FOUND (ON: the design stage links LAPACK::LAPACK privately and is compiled
# with ERMCSI_HAVE_LAPACK).

option(ERMCSI_WITH_LAPACK "Use LAPACK's real Schur form in the Lyapunov solver when found" ON)
set(ERMCSI_LAPACK_FOUND OFF)
if(ERMCSI_WITH_LAPACK)
  # Only LAPACK routines are called, no BLAS: the plain libblas/liblapack names (Debian's
  # alternatives choose reference, ATLAS or OpenBLAS at run time) rather than FindBLAS's first
  # vendor hit, which would link ATLAS's libraries by name where it happens to be installed.
  if(NOT DEFINED BLA_VENDOR)
    set(BLA_VENDOR Generic)
  endif()
  find_package(LAPACK QUIET)
  if(LAPACK_FOUND AND TARGET LAPACK::LAPACK)
    set(ERMCSI_LAPACK_FOUND ON)
  endif()
endif()
if(ERMCSI_LAPACK_FOUND)
  list(JOIN LAPACK_LIBRARIES " " ermcsi_lapack_libs)
  message(STATUS "Lyapunov solver: LAPACK's real Schur form from order 16 on (${ermcsi_lapack_libs})")
  unset(ermcsi_lapack_libs)
elseif(ERMCSI_WITH_LAPACK)
  message(STATUS "Lyapunov solver: Eigen's real Schur form at every order (LAPACK not found; "
                 "install liblapack-dev)")
else()
  message(STATUS "Lyapunov solver: Eigen's real Schur form at every order (ERMCSI_WITH_LAPACK=OFF)")
endif()
