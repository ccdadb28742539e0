ermcsi_stage(design
  SOURCES
    reference_model.cpp
    lyapunov.cpp
    lapack_schur.cpp
    francis_schur.cpp
    compensator.cpp
  DEPS ermcsi_verify)
if(ERMCSI_LAPACK_FOUND)
  target_link_libraries(ermcsi_design PRIVATE LAPACK::LAPACK)
  target_compile_definitions(ermcsi_design PRIVATE ERMCSI_HAVE_LAPACK=1)
endif()
