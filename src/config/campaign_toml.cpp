#include "campaign_toml.h"

#include <regex>
#include <sstream>

namespace ermcsi::detail {

std::pair<std::string, std::string> split_campaign_sections(const std::string& text) {
  static const std::regex header(R"(^\s*\[\[?\s*([A-Za-z0-9_."' -]+?)\s*\]\]?\s*(#.*)?$)");
  static const std::regex campaign(R"(^["']?campaign["']?(\s*\..*)?$)");
  std::istringstream in(text);
  std::string campaign_part, sim_part, line;
  bool in_campaign = false;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, header)) in_campaign = std::regex_match(m[1].str(), campaign);
    campaign_part += (in_campaign ? line : "") + "\n";
    sim_part += (in_campaign ? "" : line) + "\n";
  }
  return {campaign_part, sim_part};
}

toml::table& subtable(toml::table& t, const std::string& key) {
  if (!t[key].is_table()) t.insert_or_assign(key, toml::table{});
  return *t[key].as_table();
}

std::string to_toml_text(const toml::table& t) {
  std::ostringstream out;
  out << t << "\n";
  return out.str();
}

}  // namespace ermcsi::detail
