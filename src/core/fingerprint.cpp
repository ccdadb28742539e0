#include "ermcsi/core/fingerprint.h"

#include <algorithm>
#include <vector>

namespace ermcsi {
namespace {

struct Field {
  std::string label, value, text;
};

std::vector<Field> split(const std::string& fingerprint) {
  std::vector<Field> out;
  std::size_t begin = 0;
  while (begin <= fingerprint.size()) {
    std::size_t end = fingerprint.find('|', begin);
    if (end == std::string::npos) end = fingerprint.size();
    const std::string text = fingerprint.substr(begin, end - begin);
    std::size_t cut = text.find('=');
    if (cut == std::string::npos) cut = text.find(':');
    if (cut == std::string::npos)
      out.push_back({text, "", text});
    else
      out.push_back({text.substr(0, cut), text.substr(cut + 1), text});
    begin = end + 1;
  }
  return out;
}

std::string shorten(const std::string& s) {
  return s.size() <= 60 ? s : s.substr(0, 57) + "...";
}

}  // namespace

std::string fingerprint_difference(const std::string& found, const std::string& expected,
                                   const std::string& found_name,
                                   const std::string& expected_name) {
  std::vector<Field> a = split(found), b = split(expected);
  std::string out;
  const auto add = [&out](const std::string& part) { out += (out.empty() ? "" : ", ") + part; };
  // Identical fields cancel; a remaining pair with the same label is a changed value.
  for (auto ia = a.begin(); ia != a.end();) {
    const auto same = std::find_if(b.begin(), b.end(), [&](const Field& f) { return f.text == ia->text; });
    if (same != b.end()) {
      b.erase(same);
      ia = a.erase(ia);
    } else {
      ++ia;
    }
  }
  for (const Field& fa : a) {
    const auto match = std::find_if(b.begin(), b.end(), [&](const Field& f) {
      return f.label == fa.label && !fa.value.empty();
    });
    if (match != b.end()) {
      add(fa.label + " " + shorten(fa.value) + " ≠ " + shorten(match->value));
      b.erase(match);
    } else {
      add("only in " + found_name + ": " + shorten(fa.text));
    }
  }
  for (const Field& fb : b) add("only in " + expected_name + ": " + shorten(fb.text));
  return out;
}

}  // namespace ermcsi
