ermcsi_stage(verify
  SOURCES transfer_function.cpp paper_filters.cpp polynomial.cpp real_roots.cpp passivity.cpp osp_conditions.cpp
    spr.cpp band_evidence.cpp
  DEPS ermcsi_core)
