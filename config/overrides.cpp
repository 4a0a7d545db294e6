// --set KEY=VALUE: a TOML value (or a bare word) put into the configuration's tree.
#include "config/config.h"

#include <algorithm>
#include <cstring>
#include <regex>
#include <sstream>

#include <toml++/toml.h>

#include "config/detail/sections.h"
#include "config/detail/table_reader.h"

namespace washboard::app {
using namespace detail;

namespace {

// Whether `value` is written as a TOML number (that toml++ may still refuse as out of range):
// then it is not taken for a bare-word string.
bool looks_like_number(const std::string& value) {
  static const std::regex number(R"([+-]?[0-9][0-9_]*(\.[0-9_]+)?([eE][+-]?[0-9_]+)?)");
  return std::regex_match(value, number);
}

}  // namespace

namespace {

// A word that is no TOML value but plainly means itself (quasi-static, height, a path):
// taken as a string, as git -c and Hydra do. Whitespace, quotes, brackets, braces, '#' and
// '=' keep their TOML meaning, so that a mistyped array or table is still an error.
bool bare_word(const std::string& value) {
  if (value.empty()) return false;
  return std::none_of(value.begin(), value.end(), [](unsigned char ch) {
    return ch <= ' ' || ch == 0x7f || std::strchr("\"'[]{}#=,", ch) != nullptr;
  });
}

// VALUE of a --set as a table with one key, `value`: a TOML value, or a bare word taken as
// a string (parsed quoted, so that its node, like any other, knows the --set it came from).
toml::table parse_override_value(const std::string& value, const std::string& origin) {
  toml::table parsed;
  try {
    parsed = toml::parse("value = " + value, origin);
  } catch (const toml::parse_error& e) {
    if (looks_like_number(value)) {
      throw ConfigError(origin + ": VALUE " + value + " is out of range: " + toml_error_text(e));
    }
    if (out_of_range(e))
      throw ConfigError(origin + ": VALUE is out of range: " + toml_error_text(e));
    if (!bare_word(value)) {
      throw ConfigError(origin + ": VALUE is not a TOML value (" + std::string(e.description()) +
                        "; a string with spaces or quotes needs TOML quotes, e.g. "
                        "--set 'fit.data=\"my data.csv\"')");
    }
    try {
      parsed = toml::parse("value = \"" + value + "\"", origin);
    } catch (const toml::parse_error& quoted) {
      // Not even a string: invalid UTF-8, say (found by fuzzing).
      throw ConfigError(origin + ": VALUE is not a TOML value (" +
                        std::string(quoted.description()) + ")");
    }
  }
  // "64\nbogus = 1" would parse as two keys, and only `value` would be read.
  if (parsed.size() != 1) throw ConfigError(origin + ": VALUE must be a single TOML value");
  return parsed;
}

}  // namespace

namespace detail {

// Applies KEY=VALUE, VALUE a TOML value. A segment that is a number indexes an array
// ("case.0.damping_kg_s"); a segment naming a [[case]] selects it ("case.fig9.damping_kg_s").
void apply_override(toml::table& root, const std::string& assignment) {
  const std::string origin = "--set " + assignment;
  if (std::any_of(assignment.begin(), assignment.end(),
                  [](unsigned char ch) { return ch < ' ' || ch == 0x7f; })) {
    // A newline would let one --set carry several keys, of which only the first is read.
    throw ConfigError(origin + ": KEY=VALUE must not contain a newline or control character");
  }
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError(origin + ": expected KEY=VALUE");
  }
  const std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  toml::table parsed = parse_override_value(value, origin);
  toml::node* parsed_value = parsed.get("value");
  std::vector<std::string> parts;
  std::stringstream ks(key);
  for (std::string part; std::getline(ks, part, '.');) {
    if (part.empty()) throw ConfigError(origin + ": empty segment in KEY");
    parts.push_back(part);
  }
  toml::node* here = &root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const std::string& part = parts[i];
    if (toml::table* t = here->as_table()) {
      if (!t->get(part)) {
        if (i == 0 && std::find(kTopKeys.begin(), kTopKeys.end(), part) == kTopKeys.end()) {
          throw ConfigError(origin + ": unknown key '" + part + "' (did you mean '" +
                            nearest(part, kTopKeys) + "'?)");
        }
        t->insert(part, toml::table{});
      }
      here = t->get(part);
    } else if (toml::array* a = here->as_array()) {
      toml::node* next = nullptr;
      if (std::all_of(part.begin(), part.end(),
                      [](unsigned char ch) { return std::isdigit(ch); })) {
        // Longer than 9 digits is past any real array, and std::stoul would throw
        // out_of_range (not a ConfigError) on 20 digits.
        const std::size_t index = part.size() <= 9 ? std::stoul(part) : a->size();
        if (index < a->size()) next = a->get(index);
      } else {
        for (toml::node& item : *a) {
          if (item.is_table() && item.as_table()->get("name") &&
              item.as_table()->get("name")->value_or(std::string()) == part) {
            next = &item;
          }
        }
      }
      if (!next) throw ConfigError(origin + ": no entry '" + part + "' in '" + parts[i - 1] + "'");
      here = next;
    } else {
      throw ConfigError(origin + ": '" + part + "' is not a table");
    }
  }
  toml::table* target = here->as_table();
  if (!target) throw ConfigError(origin + ": '" + parts[parts.size() - 2] + "' is not a table");
  // A table replaced by a number would only be noticed by the next --set into it, which
  // would then be blamed: refuse here, at the override that does it.
  const toml::node* existing = target->get(parts.back());
  const bool top_table = parts.size() == 1 && parts.back() != "case";
  // [vehicle] may become mixed traffic: vehicle=[{...}, {...}], an array of tables.
  const bool traffic =
      parts.size() == 1 && parts.back() == "vehicle" && parsed_value->is_array_of_tables();
  if (!traffic && ((existing && existing->is_table() && !parsed_value->is_table()) ||
                   (top_table && !parsed_value->is_table()))) {
    throw ConfigError(origin + ": '" + key + "' is a table; set one of its keys (" + key +
                      ".KEY=VALUE) or give a table ({KEY = VALUE, ...})");
  }
  target->insert_or_assign(parts.back(), std::move(*parsed_value));
}

}  // namespace detail

}  // namespace washboard::app
