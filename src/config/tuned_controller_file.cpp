#include "ermcsi/config/tuned_controller_file.h"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "ermcsi/core/file_io.h"
#include "ermcsi/tune/tuning_problem.h"

namespace ermcsi {

Expected<ControllerSpec> parse_tuned_controller_json(const std::string& text,
                                                     const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const std::exception&) {
    return invalid_input(source + ": not JSON (expected the output of 'ermcsi-tune run --json')");
  }
  if (!j.is_object() || !j.contains("controller") || !j["controller"].is_string() ||
      !j.contains("best") || !j["best"].is_object())
    return invalid_input(source + ": not a tuning result (needs \"controller\" and \"best\" from "
                                  "'ermcsi-tune run --json')");
  if (j.value("partial", false))
    return invalid_input(source + ": partial: the tuning run was interrupted; finish it first");
  if (!j.value("feasible", true))
    return invalid_input(source + ": feasible: the tuning run found no candidate meeting its "
                                  "requirements");
  auto kind = parse_controller_kind(j["controller"].get<std::string>(), source + ": controller");
  if (!kind) return kind.error();
  ControllerSpec spec = ControllerSpec::paper(*kind);
  for (const auto& [name, value] : j["best"].items()) {
    if (!value.is_number() || !std::isfinite(value.get<double>()))
      return invalid_input(fmt::format("{}: best.{}: not a finite number", source, name));
    const Status st = apply_parameter(&spec, name, value.get<double>());
    if (!st.ok()) return invalid_input(source + ": best." + name + ": " + st.message());
  }
  return spec;
}

Expected<ControllerSpec> load_tuned_controller(const std::string& path) {
  auto text = read_text_file(path);
  if (!text) return text.error();
  return parse_tuned_controller_json(*text, path);
}

}  // namespace ermcsi
