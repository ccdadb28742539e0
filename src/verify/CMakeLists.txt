ermcsi_stage(verify
  SOURCES transfer_function.cpp paper_filters.cpp
  DEPS ermcsi_core)
