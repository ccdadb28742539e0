ermcsi_stage(tune
  SOURCES parameter_space.cpp thread_pool.cpp checkpoint.cpp optimizer.cpp tuning_problem.cpp tuning_run.cpp
    pid_defaults.cpp requirements.cpp parameter_profile.cpp
  DEPS ermcsi_sim NLopt::nlopt Ceres::ceres nlohmann_json::nlohmann_json)
