#include "ermcsi/config/toml_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <toml++/toml.h>

#include "ermcsi/core/file_io.h"

namespace ermcsi {
namespace {

const char* type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "table";
    case toml::node_type::array: return "array";
    case toml::node_type::string: return "string";
    case toml::node_type::integer: return "integer";
    case toml::node_type::floating_point: return "float";
    case toml::node_type::boolean: return "boolean";
    case toml::node_type::date: return "date";
    case toml::node_type::time: return "time";
    case toml::node_type::date_time: return "date-time";
    default: return "nothing";
  }
}

std::string join(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

std::string one_line(std::string_view text) {
  std::string out(text);
  for (char& c : out)
    if (c == '\n' || c == '\r') c = ' ';
  return out;
}

// Reads a numeric node as a finite double; integers are accepted (users write `dof = 2` and
// `zeta = 1` alike).
bool as_number(const toml::node& node, double* out) {
  if (auto v = node.value_exact<double>()) {
    *out = *v;
    return true;
  }
  if (auto i = node.value_exact<int64_t>()) {
    *out = static_cast<double>(*i);
    return true;
  }
  return false;
}

}  // namespace

Expected<TomlDocument> TomlDocument::parse(const std::string& text, const std::string& source) {
  TomlDocument doc;
  doc.source_ = source;
  try {
    doc.table_ = std::make_shared<toml::table>(toml::parse(text, source));
  } catch (const toml::parse_error& e) {
    return invalid_input(fmt::format("{}:{}:{}: TOML syntax error: {}", source,
                                     e.source().begin.line, e.source().begin.column,
                                     one_line(e.description())));
  }
  return doc;
}

Expected<TomlDocument> TomlDocument::parse_file(const std::string& path) {
  auto text = read_text_file(path);
  if (!text) return text.error();
  return parse(*text, path);
}

TableReader::TableReader(const TomlDocument& document)
    : TableReader(&document.table(), "", document.source(), std::make_shared<Tracker>()) {}

TableReader::TableReader(const toml::table* table, std::string prefix, std::string source,
                         std::shared_ptr<Tracker> tracker)
    : table_(table),
      prefix_(std::move(prefix)),
      source_(std::move(source)),
      tracker_(std::move(tracker)) {}

bool TableReader::has(const std::string& key) const {
  tracker_->asked.insert(field(key));  // a key asked about is a known key (for suggestions)
  return table_->contains(key);
}

std::string TableReader::field(const std::string& key) const { return join(prefix_, key); }

const toml::node* TableReader::lookup(const std::string& key) const {
  tracker_->asked.insert(field(key));
  return table_->get(key);
}

std::string TableReader::location(const toml::node* node) const {
  if (node == nullptr || !node->source().begin) return source_;
  return fmt::format("{}:{}:{}", source_, node->source().begin.line, node->source().begin.column);
}

Error TableReader::error_at(const std::string& key, const std::string& message) const {
  return invalid_input(fmt::format("{}: {}: {}", location(table_->get(key)), field(key), message));
}

Error TableReader::locate(const Error& error) const {
  const std::string& msg = error.message;
  const std::size_t colon = msg.find(": ");
  if (colon == std::string::npos) return error;
  const std::string path = msg.substr(0, colon);
  // Walk "a.b[2].c": keys separated by '.', each optionally indexed (1-based) into an array.
  const toml::node* node = nullptr;
  const toml::table* table = table_;
  std::size_t pos = 0;
  while (pos <= path.size()) {
    std::size_t end = path.find('.', pos);
    if (end == std::string::npos) end = path.size();
    std::string key = path.substr(pos, end - pos);
    long index = 0;
    if (const std::size_t open = key.find('['); open != std::string::npos) {
      index = std::strtol(key.c_str() + open + 1, nullptr, 10);
      key = key.substr(0, open);
      if (index < 1) return error;
    }
    if (table == nullptr || key.empty()) return error;
    node = table->get(key);
    if (node == nullptr) return error;
    if (index > 0) {
      const toml::array* array = node->as_array();
      if (array == nullptr || static_cast<std::size_t>(index) > array->size()) return error;
      node = array->get(static_cast<std::size_t>(index - 1));
    }
    table = node->as_table();
    pos = end + 1;
  }
  return make_error(error.code, fmt::format("{}: {}: {}", location(node), join(prefix_, path),
                                            msg.substr(colon + 2)));
}

Status TableReader::get_number(const std::string& key, double* out) const {
  const toml::node* node = lookup(key);
  if (node == nullptr) return Status::Ok();
  double v = 0;
  if (!as_number(*node, &v))
    return error_at(key, fmt::format("expected a number, got a {}", type_name(*node)));
  if (!std::isfinite(v)) return error_at(key, "expected a finite number, got " + fmt::format("{}", v));
  *out = v;
  return Status::Ok();
}

Status TableReader::get_number(const std::string& key, std::optional<double>* out) const {
  double v = 0;
  const bool present = has(key);
  ERMCSI_RETURN_IF_ERROR(get_number(key, &v));
  if (present) *out = v;
  return Status::Ok();
}

Status TableReader::get_int(const std::string& key, long long* out) const {
  const toml::node* node = lookup(key);
  if (node == nullptr) return Status::Ok();
  auto v = node->value_exact<int64_t>();
  if (!v) return error_at(key, fmt::format("expected an integer, got a {}", type_name(*node)));
  *out = *v;
  return Status::Ok();
}

Status TableReader::get_int(const std::string& key, int* out) const {
  long long v = *out;
  ERMCSI_RETURN_IF_ERROR(get_int(key, &v));
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    return error_at(key, fmt::format("integer {} is out of range", v));
  *out = static_cast<int>(v);
  return Status::Ok();
}

Status TableReader::get_string(const std::string& key, std::string* out) const {
  const toml::node* node = lookup(key);
  if (node == nullptr) return Status::Ok();
  auto v = node->value_exact<std::string>();
  if (!v) return error_at(key, fmt::format("expected a string, got a {}", type_name(*node)));
  *out = *v;
  return Status::Ok();
}

Status TableReader::get_bool(const std::string& key, bool* out) const {
  const toml::node* node = lookup(key);
  if (node == nullptr) return Status::Ok();
  auto v = node->value_exact<bool>();
  if (!v) return error_at(key, fmt::format("expected true or false, got a {}", type_name(*node)));
  *out = *v;
  return Status::Ok();
}

Status TableReader::get_number_list(const std::string& key, std::vector<double>* out) const {
  const toml::node* node = lookup(key);
  if (node == nullptr) return Status::Ok();
  const toml::array* array = node->as_array();
  if (array == nullptr)
    return error_at(key, fmt::format("expected an array of numbers, got a {}", type_name(*node)));
  std::vector<double> values;
  for (size_t i = 0; i < array->size(); ++i) {
    double v = 0;
    if (!as_number((*array)[i], &v))
      return error_at(key, fmt::format("entry {} is a {}, expected a number", i + 1,
                                       type_name((*array)[i])));
    if (!std::isfinite(v)) return error_at(key, fmt::format("entry {} is not finite", i + 1));
    values.push_back(v);
  }
  *out = std::move(values);
  return Status::Ok();
}

Status TableReader::get_string_list(const std::string& key, std::vector<std::string>* out) const {
  const toml::node* node = lookup(key);
  if (node == nullptr) return Status::Ok();
  const toml::array* array = node->as_array();
  if (array == nullptr)
    return error_at(key, fmt::format("expected an array of strings, got a {}", type_name(*node)));
  std::vector<std::string> values;
  for (size_t i = 0; i < array->size(); ++i) {
    auto v = (*array)[i].value_exact<std::string>();
    if (!v)
      return error_at(key, fmt::format("entry {} is a {}, expected a string", i + 1,
                                       type_name((*array)[i])));
    values.push_back(*v);
  }
  *out = std::move(values);
  return Status::Ok();
}

Status TableReader::get_number_or_list(const std::string& key, std::vector<double>* out) const {
  const toml::node* node = table_->get(key);
  if (node != nullptr && !node->is_array()) {
    double v = 0;
    ERMCSI_RETURN_IF_ERROR(get_number(key, &v));
    *out = {v};
    return Status::Ok();
  }
  return get_number_list(key, out);
}

Status TableReader::get_table(const std::string& key, std::optional<TableReader>* out) const {
  const toml::node* node = lookup(key);
  if (node == nullptr) return Status::Ok();
  const toml::table* table = node->as_table();
  if (table == nullptr)
    return error_at(key, fmt::format("expected a table, got a {}", type_name(*node)));
  *out = TableReader(table, field(key), source_, tracker_);
  return Status::Ok();
}

Status TableReader::get_table_array(const std::string& key, std::vector<TableReader>* out) const {
  const toml::node* node = lookup(key);
  if (node == nullptr) return Status::Ok();
  const toml::array* array = node->as_array();
  if (array == nullptr || (!array->empty() && !array->is_array_of_tables()))
    return error_at(key, fmt::format("expected an array of tables ([[{}]]), got a {}", key,
                                     type_name(*node)));
  std::vector<TableReader> readers;
  for (size_t i = 0; i < array->size(); ++i) {
    const std::string path = fmt::format("{}[{}]", field(key), i + 1);
    tracker_->asked.insert(path);
    readers.push_back(TableReader((*array)[i].as_table(), path, source_, tracker_));
  }
  *out = std::move(readers);
  return Status::Ok();
}

Status TableReader::finish() const {
  // Depth-first over the document: the first key no getter asked for is an error.
  std::function<Status(const toml::table&, const std::string&)> walk =
      [&](const toml::table& table, const std::string& prefix) -> Status {
    for (const auto& [k, node] : table) {
      const std::string key(k.str());
      const std::string path = join(prefix, key);
      if (tracker_->asked.count(path) == 0) {
        std::vector<std::string> siblings;
        for (const auto& asked : tracker_->asked) {
          const size_t dot = asked.rfind('.');
          const std::string parent = dot == std::string::npos ? "" : asked.substr(0, dot);
          if (parent == prefix)
            siblings.push_back(dot == std::string::npos ? asked : asked.substr(dot + 1));
        }
        const std::string hint = did_you_mean(key, siblings);
        const auto& begin = k.source().begin;  // the key itself, not its value
        const std::string where =
            begin ? fmt::format("{}:{}:{}", source_, begin.line, begin.column) : source_;
        return invalid_input(fmt::format("{}: unknown key '{}'{}", where, path, hint));
      }
      if (const toml::table* sub = node.as_table()) {
        ERMCSI_RETURN_IF_ERROR(walk(*sub, path));
      } else if (const toml::array* array = node.as_array(); array && array->is_array_of_tables()) {
        for (size_t i = 0; i < array->size(); ++i)
          ERMCSI_RETURN_IF_ERROR(walk(*(*array)[i].as_table(), fmt::format("{}[{}]", path, i + 1)));
      }
    }
    return Status::Ok();
  };
  return walk(*table_, prefix_);
}

}  // namespace ermcsi
