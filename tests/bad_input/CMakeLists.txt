# The bad-input corpus: every [[case]] of cases.toml becomes one ctest test that runs the real
# executable (see run_case.cpp for what each case asserts).
add_executable(bad_input_run_case run_case.cpp)
target_link_libraries(bad_input_run_case PRIVATE tomlplusplus::tomlplusplus)
set(cases_file ${CMAKE_CURRENT_SOURCE_DIR}/cases.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${cases_file})
file(STRINGS ${cases_file} case_lines REGEX "^name = \"")
set(tool_design ermcsi-design)
set(tool_verify ermcsi-verify)
set(tool_simulate ermcsi-tune)
set(tool_run ermcsi-tune)
set(tool_robot ermcsi-tune)
set(tool_campaign ermcsi-tune)
foreach(line IN LISTS case_lines)
  string(REGEX REPLACE "^name = \"(.*)\"$" "\\1" case_name "${line}")
  string(REGEX REPLACE ":.*" "" prefix "${case_name}")
  if(NOT TARGET ${tool_${prefix}})
    continue()  # that tool is not part of this build
  endif()
  add_test(NAME "bad input: ${case_name}"
           COMMAND bad_input_run_case ${cases_file} "${case_name}" ${PROJECT_BINARY_DIR}/tools)
  set_tests_properties("bad input: ${case_name}" PROPERTIES LABELS bad_input)
endforeach()
