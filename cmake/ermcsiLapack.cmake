# LAPACK for the Lyapunov solver's larger orders (src/design/lapack_schur.cpp): the real Schur
# form from dgehrd + dorghr + dhseqr from order 16 on. Off by default, because measured it is
# not faster than Eigen's RealSchur compiled at -O3 (n = 60: 1.33 ms reference LAPACK 3.11,
# 1.07 ms ATLAS, about 0.85-1.2 ms OpenBLAS 0.3.21, against Eigen's 0.85 ms; the numbers in
# src/design/lyapunov.cpp at kLargeOrder); it stays for a faster LAPACK (an optimised dlahqr) and
# as the tested second factorisation. Those timings predate src/design/francis_schur.cpp, the
# default from order 16 on (Eigen's RealSchur algorithm with its reflectors inlined, about half
# RealSchur's instructions at n = 60), which widens the gap. Without LAPACK the solver uses
# Eigen's algorithm at every order, with the same results to rounding.
#
# Result: ERMCSI_LAPACK_FOUND (ON: the design stage links LAPACK::LAPACK privately and is compiled
# with ERMCSI_HAVE_LAPACK).

option(ERMCSI_WITH_LAPACK "Use LAPACK's real Schur form in the Lyapunov solver (n >= 16) when found" OFF)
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
  message(STATUS "Lyapunov solver: Eigen's real Schur algorithm at every order, inlined from "
                 "order 16 on (ERMCSI_WITH_LAPACK=OFF, the default: LAPACK's is not faster)")
endif()
