// Helpers of the campaign config: splitting a file into its [campaign] part and its simulate
// part (line numbers kept, so messages point at the user's file), and editing toml++ tables.
#pragma once

#include <string>
#include <toml++/toml.h>
#include <utility>

namespace ermcsi::detail {

/// (campaign part, simulate part) of `text`: each keeps its own lines and blanks the others'.
/// A [campaign], [campaign.x] or [[campaign.x]] header starts the campaign part; the next other
/// header ends it.
std::pair<std::string, std::string> split_campaign_sections(const std::string& text);

/// The sub-table `key` of `t`, created when absent (replacing a non-table value).
toml::table& subtable(toml::table& t, const std::string& key);

/// `t` as TOML text.
std::string to_toml_text(const toml::table& t);

}  // namespace ermcsi::detail
