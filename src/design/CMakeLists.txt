ermcsi_stage(design
  SOURCES
    reference_model.cpp
    lyapunov.cpp
    compensator.cpp
  DEPS ermcsi_verify)
