// Strict TOML reading for every config file: typed getters whose errors name the file, line,
// column and dotted key, and an unknown-key check so that a typo ("zeeta") is an error with a
// suggestion rather than a silently ignored setting.
#pragma once

#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "ermcsi/core/status.h"
#include "ermcsi/core/suggest.h"  // edit_distance, did_you_mean

namespace toml {
inline namespace v3 {
class table;
class node;
}  // namespace v3
}  // namespace toml

namespace ermcsi {

/// A parsed TOML document. Owns the tree; TableReaders point into it.
class TomlDocument {
 public:
  /// Parses `text`; `source` (usually the path) prefixes error messages: "a.toml:3:7: ...".
  static Expected<TomlDocument> parse(const std::string& text, const std::string& source);
  /// Reads and parses a file.
  static Expected<TomlDocument> parse_file(const std::string& path);

  const toml::table& table() const { return *table_; }
  const std::string& source() const { return source_; }

 private:
  std::shared_ptr<toml::table> table_;
  std::string source_;
};

/// Typed, tracked access to one table of a document. Getters leave `*out` unchanged when the key
/// is absent (so Options defaults stand) and return an error when it has the wrong type or a
/// non-finite number. Every key asked for is remembered, present or not; `finish()` on the root
/// reader then reports the first key in the file that no getter asked for.
class TableReader {
 public:
  /// The reader of the document's root table.
  explicit TableReader(const TomlDocument& document);

  /// Whether `key` is present. Counts as asking for it: a known key, for finish()'s suggestions.
  bool has(const std::string& key) const;
  /// "prefix.key" as used in messages.
  std::string field(const std::string& key) const;

  Status get_number(const std::string& key, double* out) const;
  Status get_number(const std::string& key, std::optional<double>* out) const;
  Status get_int(const std::string& key, long long* out) const;
  Status get_int(const std::string& key, int* out) const;
  Status get_string(const std::string& key, std::string* out) const;
  Status get_bool(const std::string& key, bool* out) const;
  /// An array of numbers (integers allowed).
  Status get_number_list(const std::string& key, std::vector<double>* out) const;
  /// An array of strings.
  Status get_string_list(const std::string& key, std::vector<std::string>* out) const;
  /// Either a single number or an array of numbers (e.g. one value for all joints, or per joint).
  Status get_number_or_list(const std::string& key, std::vector<double>* out) const;
  /// A sub-table; `*out` stays empty when the key is absent.
  Status get_table(const std::string& key, std::optional<TableReader>* out) const;
  /// An array of tables ([[key]]); `*out` stays empty when absent.
  Status get_table_array(const std::string& key, std::vector<TableReader>* out) const;

  /// An input error located at `key` ("file:line:col: prefix.key: message").
  Error error_at(const std::string& key, const std::string& message) const;

  /// A validation error of values read from this table, located in the file: when `error`'s
  /// message starts with a field path relative to this table ("duration: …",
  /// "torque_limits[2]: …", "noise.hold: …", "reference[1].period: …") that exists in the
  /// document, the result reads "file:line:col: prefix.path: …" at that value; otherwise `error`
  /// is returned unchanged.
  Error locate(const Error& error) const;

  /// Error naming the first key of the whole document that was never asked for, with the closest
  /// asked-for sibling as a suggestion. Call once, on the root reader, after reading everything.
  Status finish() const;

 private:
  struct Tracker {
    std::set<std::string> asked;  ///< dotted paths any getter asked for
  };
  TableReader(const toml::table* table, std::string prefix, std::string source,
              std::shared_ptr<Tracker> tracker);
  const toml::node* lookup(const std::string& key) const;
  std::string location(const toml::node* node) const;

  const toml::table* table_;
  std::string prefix_;
  std::string source_;
  std::shared_ptr<Tracker> tracker_;
};

}  // namespace ermcsi
