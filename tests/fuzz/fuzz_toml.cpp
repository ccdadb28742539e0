// libFuzzer target: the strict TOML reader, driven the way the config loaders drive it.
#include <cstdint>
#include <string>

#include "ermcsi/config/toml_reader.h"
#include "fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto doc = ermcsi::TomlDocument::parse(text, "fuzz.toml");
  if (!doc) {
    ermcsi_fuzz::require_clean_error(doc.error());
    return 0;
  }
  ermcsi::TableReader root(*doc);
  double number = 0;
  int integer = 0;
  std::string text_value;
  std::vector<double> list;
  std::optional<ermcsi::TableReader> model;
  std::vector<ermcsi::TableReader> joints;
  for (const ermcsi::Status& s :
       {root.get_number("alpha", &number), root.get_int("dof", &integer),
        root.get_string("controller", &text_value), root.get_number_or_list("d", &list),
        root.get_table("model", &model), root.get_table_array("joint", &joints)}) {
    if (!s.ok()) ermcsi_fuzz::require_clean_error(s.error());
  }
  if (model) {
    const ermcsi::Status s = model->get_number("zeta", &number);
    if (!s.ok()) ermcsi_fuzz::require_clean_error(s.error());
  }
  const ermcsi::Status finished = root.finish();
  if (!finished.ok()) ermcsi_fuzz::require_clean_error(finished.error());
  return 0;
}
