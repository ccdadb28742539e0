# The campaign stage: uncertainty models, sampling designs, Monte Carlo statistics and the
# distribution of a campaign's simulations over threads and MPI ranks.
find_package(Boost 1.74 REQUIRED)  # header-only: Boost.Random's Sobol engine, Boost.Math's Φ⁻¹
if(ERMCSI_WITH_MPI)
  set(campaign_mpi_source mpi_runner.cpp)
else()
  set(campaign_mpi_source mpi_stub.cpp)
endif()
ermcsi_stage(campaign
  SOURCES
    uncertainty.cpp
    sampling.cpp
    statistics.cpp
    sample_metrics.cpp
    results_file.cpp
    campaign_spec.cpp
    campaign_statistics.cpp
    task_runner.cpp
    campaign_run.cpp
    ${campaign_mpi_source}
  DEPS ermcsi_sim nlohmann_json::nlohmann_json fmt::fmt)
# Include directory only (no imported target), so the installed package needs no Boost.
target_include_directories(ermcsi_campaign SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})
if(ERMCSI_WITH_MPI)
  target_link_libraries(ermcsi_campaign PRIVATE MPI::MPI_CXX)
endif()
