# Speed figures (not tests): one Google Benchmark executable per file.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source IN LISTS bench_sources)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ermcsi benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE ERMCSI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
if(ERMCSI_WITH_MPI)
  add_executable(mpi_dispatch_pingpong mpi/mpi_dispatch_pingpong.cpp)
  target_link_libraries(mpi_dispatch_pingpong PRIVATE MPI::MPI_CXX)
endif()
# The Lyapunov benchmark also times the solver's Eigen-only path (src/design/lyapunov_internal.h).
target_include_directories(bench_lyapunov PRIVATE ${PROJECT_SOURCE_DIR}/src)
