#include "fit/consolidation_data.h"

#include <charconv>
#include <cmath>
#include <numbers>

#include "core/input_file.h"
#include "core/message_text.h"
#include "core/number_text.h"
#include "fit/input_error.h"

namespace washboard::fit {

namespace {

constexpr std::string_view kHeader = "mass_kg,time_s,settlement_mm";
constexpr std::string_view kColumns[3] = {"mass_kg", "time_s", "settlement_mm"};

std::string_view trim(std::string_view s) {
  const char* ws = " \t\r\n\v\f";
  const auto b = s.find_first_not_of(ws);
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

std::vector<std::string_view> split_commas(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const auto comma = s.find(',', start);
    out.push_back(trim(s.substr(start, comma == std::string_view::npos ? s.npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

// A token as the message shows it: control bytes escaped, long ones cut (core/message_text.h).
std::string quoted(std::string_view s) {
  return core::quoted_token(s);
}

// The shortest text that reads back as the same number (core/number_text.h).
std::string format_number(double v) {
  return core::shortest(v);
}

double positive_metadata(const std::string& name, int line, const std::string& key,
                         std::string_view value) {
  double v = 0;
  if (core::parse_double(value, v) != core::ParseStatus::kOk || !std::isfinite(v) || v <= 0)
    throw InputError(name, line,
                     "metadata " + key + " must be a positive number, got " + quoted(value));
  return v;
}

}  // namespace

double pressure_Pa(double mass_kg, double specimen_diameter_m, double gravity_m_s2) {
  const double r = 0.5 * specimen_diameter_m;
  return mass_kg * gravity_m_s2 / (std::numbers::pi * r * r);
}

Dataset parse_consolidation_csv(std::string_view text, const std::string& name) {
  Dataset ds;
  ds.source = name;
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  if (trim(text).empty()) throw InputError(name, 0, "empty file: no header and no readings");

  std::map<std::string, int> metadata_line;
  bool have_header = false;
  int header_line = 0;
  int line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const auto nl = text.find('\n', pos);
    const std::string_view raw =
        text.substr(pos, nl == std::string_view::npos ? text.npos : nl - pos);
    pos = (nl == std::string_view::npos) ? text.size() + 1 : nl + 1;
    ++line_no;
    const std::string_view line = trim(raw);
    if (line.empty()) continue;

    if (line.front() == '#') {
      const std::string_view body = trim(line.substr(1));
      const auto colon = body.find(':');
      // Metadata describes the whole data set, so it has to come before the readings; a '#'
      // line without "key: value" is a comment and allowed anywhere.
      if (colon == std::string_view::npos || trim(body.substr(0, colon)).empty()) continue;
      const std::string key(trim(body.substr(0, colon)));
      const std::string_view value = trim(body.substr(colon + 1));
      if (have_header)
        throw InputError(name, line_no, "metadata line '# " + key + ": ...' after the header row");
      if (metadata_line.count(key))
        throw InputError(name, line_no,
                         "metadata key " + quoted(key) + " repeated (first on line " +
                             std::to_string(metadata_line[key]) + ")");
      metadata_line[key] = line_no;
      ds.metadata[key] = std::string(value);
      if (key == "specimen_diameter_m") {
        ds.specimen_diameter_m = positive_metadata(name, line_no, key, value);
      } else if (key == "specimen_height_m") {
        ds.specimen_height_m = positive_metadata(name, line_no, key, value);
      } else if (key == "synthetic") {
        if (value == "true")
          ds.synthetic = true;
        else if (value == "false")
          ds.synthetic = false;
        else
          throw InputError(name, line_no,
                           "metadata synthetic must be true or false, got " + quoted(value));
      } else if (key == "seed") {
        unsigned long long seed = 0;
        const auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), seed);
        if (ec != std::errc() || ptr != value.data() + value.size())
          throw InputError(name, line_no,
                           "metadata seed must be a non-negative integer, got " + quoted(value));
      }
      continue;
    }

    if (!have_header) {
      if (line != kHeader) {
        const auto cols = split_commas(line);
        for (std::size_t i = 0; i < 3; ++i) {
          if (i >= cols.size())
            throw InputError(name, line_no,
                             "header row is missing column " + quoted(kColumns[i]) +
                                 " (expected '" + std::string(kHeader) + "')");
          if (cols[i] != kColumns[i])
            throw InputError(name, line_no,
                             "header column " + std::to_string(i + 1) + " is " + quoted(cols[i]) +
                                 ", expected " + quoted(kColumns[i]) + " (header must be '" +
                                 std::string(kHeader) + "')");
        }
        throw InputError(name, line_no,
                         "header row has " + count_noun(static_cast<long>(cols.size()), "column") +
                             ", expected exactly '" + std::string(kHeader) + "'");
      }
      have_header = true;
      header_line = line_no;
      continue;
    }

    const auto cols = split_commas(line);
    if (cols.size() != 3)
      throw InputError(name, line_no,
                       "expected 3 columns (mass_kg,time_s,settlement_mm), found " +
                           std::to_string(cols.size()));
    double v[3];
    for (int i = 0; i < 3; ++i) {
      // from_chars takes "nan" and "inf": refused next, so that the message can say so.
      if (const auto status = core::parse_double(cols[i], v[i]); status != core::ParseStatus::kOk)
        throw InputError(name, line_no,
                         std::string(kColumns[i]) + " " + core::number_refusal(status, cols[i]));
      if (!std::isfinite(v[i]))
        throw InputError(name, line_no,
                         std::string(kColumns[i]) + " must be finite, got " + quoted(cols[i]));
    }
    const double mass = v[0], time = v[1], settlement = v[2];
    if (mass <= 0)
      throw InputError(name, line_no, "mass_kg must be positive, got " + quoted(cols[0]));
    if (time <= 0)
      throw InputError(
          name, line_no,
          "time_s must be positive (t = 0, settlement 0 is implied), got " + quoted(cols[1]));
    if (settlement > 0)
      throw InputError(name, line_no,
                       "settlement_mm must be <= 0 (downward), got " + quoted(cols[2]));

    if (ds.loads.empty() || ds.loads.back().mass_kg != mass) {
      for (const Load& l : ds.loads)
        if (l.mass_kg == mass)
          throw InputError(name, line_no,
                           "readings of load " + format_number(mass) +
                               " kg are not contiguous (the load started on line " +
                               std::to_string(l.first_line) + ")");
      Load l;
      l.mass_kg = mass;
      l.pressure_Pa = pressure_Pa(mass, ds.specimen_diameter_m);
      l.first_line = line_no;
      ds.loads.push_back(std::move(l));
    }
    Load& load = ds.loads.back();
    if (!load.readings.empty()) {
      const Reading& prev = load.readings.back();
      if (time == prev.time_s)
        throw InputError(name, line_no,
                         "duplicate reading: load " + format_number(mass) + " kg at time_s " +
                             format_number(time) + " already read on line " +
                             std::to_string(prev.line));
      if (time < prev.time_s)
        throw InputError(name, line_no,
                         "time_s " + format_number(time) + " does not increase within load " +
                             format_number(mass) + " kg (previous reading " +
                             format_number(prev.time_s) + " s on line " +
                             std::to_string(prev.line) + ")");
    }
    load.readings.push_back({time, settlement, line_no});
  }

  if (!have_header)
    throw InputError(name, 0, "no header row '" + std::string(kHeader) + "' and no readings");
  if (ds.loads.empty()) throw InputError(name, header_line, "no readings after the header row");
  return ds;
}

Dataset read_consolidation_csv(const std::string& path) {
  return parse_consolidation_csv(
      core::read_input_file(path, core::kCsvLimitBytes, "the consolidation data"), path);
}

}  // namespace washboard::fit
