ermcsi_stage(core
  SOURCES checks.cpp parse.cpp file_io.cpp interrupt.cpp progress.cpp limits.cpp suggest.cpp fingerprint.cpp
  DEPS Eigen3::Eigen fmt::fmt)
