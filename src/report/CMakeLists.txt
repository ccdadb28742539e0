# The report stage renders the result structs of every earlier stage.
set(report_deps ermcsi_core nlohmann_json::nlohmann_json)
foreach(stage verify design sim tune campaign studies)
  if(TARGET ermcsi_${stage})
    list(APPEND report_deps ermcsi_${stage})
  endif()
endforeach()
ermcsi_stage(report
  SOURCES
    svg_plot.cpp
    markdown.cpp
    json_values.cpp
    design_report.cpp
    filter_report.cpp
    filter_figures.cpp
    tuning_report.cpp
    tuning_report_sections.cpp
    simulation_report.cpp
    trajectory_csv.cpp
    shortest_double.cpp
    simulation_figures.cpp
    simulation_tables.cpp
    paper_simulation_report.cpp
    robot_report.cpp
    campaign_report.cpp
    campaign_markdown.cpp
    mat_export.cpp
    ${PROJECT_BINARY_DIR}/generated/build_commit.cpp
  DEPS ${report_deps})
# build_commit.cpp: the commit every report's provenance footer names, re-queried at each build
# (cmake/ermcsiBuildCommit.cmake rewrites it only when the commit changes).
find_package(Git QUIET)
add_custom_target(ermcsi_build_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUTPUT=${PROJECT_BINARY_DIR}/generated/build_commit.cpp
          -DGIT_EXECUTABLE=${GIT_EXECUTABLE} -P ${PROJECT_SOURCE_DIR}/cmake/ermcsiBuildCommit.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/build_commit.cpp
  VERBATIM)
add_dependencies(ermcsi_report ermcsi_build_commit)
