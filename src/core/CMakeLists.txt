ermcsi_stage(core
  SOURCES checks.cpp parse.cpp file_io.cpp interrupt.cpp progress.cpp limits.cpp suggest.cpp fingerprint.cpp
          mat_read.cpp mat_write.cpp matio_handles.cpp
  DEPS Eigen3::Eigen fmt::fmt)
target_link_libraries(ermcsi_core PRIVATE PkgConfig::matio)  # MAT-files (mat_file.h)
