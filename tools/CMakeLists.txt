# Thin CLI mains: parse flags, call one library entry point, print, map Status to exit code.
add_library(ermcsi_cli STATIC cli_common.cpp)
target_include_directories(ermcsi_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ermcsi_cli PUBLIC ermcsi CLI11::CLI11 fmt::fmt)
# --version names the dependency versions; these come from their CMake packages (the others
# from their headers or, for shared libraries, from the library at run time: cli_common.cpp).
# urdfdom's package has no version file, but its pkg-config file states it.
set(urdfdom_version "${urdfdom_VERSION}")
if(NOT urdfdom_version AND EXISTS "${urdfdom_DIR}/../../pkgconfig/urdfdom.pc")
  file(STRINGS "${urdfdom_DIR}/../../pkgconfig/urdfdom.pc" urdfdom_pc REGEX "^Version:")
  string(REGEX REPLACE "^Version: *" "" urdfdom_version "${urdfdom_pc}")
endif()
if(NOT urdfdom_version)
  set(urdfdom_version "unknown")
endif()
target_compile_definitions(ermcsi_cli PRIVATE
  ERMCSI_OROCOS_KDL_VERSION="${orocos_kdl_VERSION}"
  ERMCSI_URDFDOM_VERSION="${urdfdom_version}"
  ERMCSI_TOMLPLUSPLUS_VERSION="${tomlplusplus_VERSION}"
  ERMCSI_NLOHMANN_JSON_VERSION="${nlohmann_json_VERSION}")

add_executable(ermcsi-design ermcsi-design.cpp)
target_link_libraries(ermcsi-design PRIVATE ermcsi_cli)
add_executable(ermcsi-verify ermcsi-verify.cpp)
target_link_libraries(ermcsi-verify PRIVATE ermcsi_cli)

# The paper reproduction (README's first command): regenerates reports/paper/.
add_custom_target(paper
  COMMAND bash ${PROJECT_SOURCE_DIR}/tools/reproduce-paper.sh ${CMAKE_CURRENT_BINARY_DIR}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  USES_TERMINAL
  COMMENT "Reproducing the paper into reports/paper/")
add_dependencies(paper ermcsi-design)
add_dependencies(paper ermcsi-verify)

# ermcsi-tune: `simulate` (issue 4) and, once the tune stage exists, `run` (issue 5).
add_executable(ermcsi-tune ermcsi-tune.cpp tune_simulate_cmd.cpp tune_campaign_cmd.cpp)
target_link_libraries(ermcsi-tune PRIVATE ermcsi_cli)
if(TARGET ermcsi_tune AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tune_run_cmd.cpp)
  target_sources(ermcsi-tune PRIVATE tune_run_cmd.cpp robot_report_cmd.cpp)
  target_compile_definitions(ermcsi-tune PRIVATE ERMCSI_HAVE_TUNE_RUN)
endif()
add_dependencies(paper ermcsi-tune)

install(TARGETS ermcsi-design ermcsi-verify ermcsi-tune RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
