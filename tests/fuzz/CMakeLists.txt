# libFuzzer targets (clang only): each links the stage that owns the parser under test.
set(fuzz_targets
  "fuzz_coefficients:ermcsi_core"
  "fuzz_matrix:ermcsi_core"
  "fuzz_toml:ermcsi_config"
  "fuzz_config:ermcsi_config")
foreach(entry IN LISTS fuzz_targets)
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 lib)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${lib})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
