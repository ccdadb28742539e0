// libFuzzer target: the three TOML config loaders (design, simulation, tuning), which add
// semantic validation on top of the TOML reader. The first byte picks the loader; the file-based
// loaders read the input from a per-process temporary file, as the CLIs read the user's file.
#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <string>

#include "ermcsi/config/design_config.h"
#include "ermcsi/config/scenario_config.h"
#include "ermcsi/config/tuning_config.h"
#include "fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const int loader = data[0] % 3;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  static const std::string path = "/tmp/ermcsi-fuzz-config-" + std::to_string(::getpid()) + ".toml";
  if (loader == 1) {
    ermcsi::SimulationConfig config;
    const ermcsi::Status s = ermcsi::apply_simulation_toml(text, "fuzz.toml", &config);
    if (!s.ok()) ermcsi_fuzz::require_clean_error(s.error());
    return 0;
  }
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
  }
  if (loader == 0) {
    auto design = ermcsi::load_design_config(path);
    if (!design) ermcsi_fuzz::require_clean_error(design.error());
  } else {
    auto tuning = ermcsi::load_tuning_config(path);
    if (!tuning) ermcsi_fuzz::require_clean_error(tuning.error());
  }
  return 0;
}
