ermcsi_stage(tune
  SOURCES parameter_space.cpp thread_pool.cpp checkpoint.cpp optimizer.cpp
  DEPS ermcsi_verify NLopt::nlopt Ceres::ceres nlohmann_json::nlohmann_json)
