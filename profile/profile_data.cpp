#include "profile/profile_data.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/interrupt.h"
#include "core/message_text.h"
#include "core/number_text.h"

namespace washboard::profile {

namespace {

std::string number_text(double v) {
  return core::shortest(v);
}

// A token as the message shows it (core/message_text.h).
std::string quoted(std::string_view s) {
  return core::quoted_token(s);
}

bool is_separator(char c) {
  return c == ' ' || c == '\t' || c == ',' || c == '\r' || c == '\v' || c == '\f';
}

// The first two fields of a line and how many there are: no allocation per line.
struct Fields {
  std::string_view first[2];
  std::size_t count = 0;
  std::size_t size() const { return count; }
  bool empty() const { return count == 0; }
  std::string_view operator[](std::size_t i) const { return first[i]; }
};

Fields fields_of(std::string_view line) {
  Fields out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_separator(line[i])) ++i;
    const std::size_t b = i;
    while (i < line.size() && !is_separator(line[i])) ++i;
    if (i > b) {
      if (out.count < 2) out.first[out.count] = line.substr(b, i - b);
      ++out.count;
    }
  }
  return out;
}

// The lines of one file, fed one at a time; finish() checks the whole and grids it.
class Reader {
 public:
  Reader(std::string name, const ProfileReadOptions& options)
      : name_(std::move(name)), options_(options) {}

  void line(std::string_view raw) {
    ++line_no_;
    if (line_no_ == 1 && raw.starts_with("\xEF\xBB\xBF")) raw.remove_prefix(3);
    const auto hash = raw.find('#');
    const auto fields = fields_of(raw.substr(0, hash));
    if (fields.empty()) return;
    double v[2] = {0, 0};
    const bool first_is_number = core::parse_double(fields[0], v[0]) == core::ParseStatus::kOk;
    if (!first_is_number && x_.empty() && !seen_header_) {
      seen_header_ = true;  // a header of any text, before the first point
      return;
    }
    if (fields.size() != 2)
      fail(line_no_,
           "expected 2 columns (distance, height), found " + std::to_string(fields.size()));
    static constexpr const char* kNames[2] = {"distance", "height"};
    for (int i = 0; i < 2; ++i) {
      // from_chars takes "nan" and "inf": refused next, so that the message can say so.
      if (const auto status = core::parse_double(fields[i], v[i]); status != core::ParseStatus::kOk)
        fail(line_no_, std::string(kNames[i]) + " " + core::number_refusal(status, fields[i]));
      if (!std::isfinite(v[i]))
        fail(line_no_, std::string(kNames[i]) + " must be finite, got " + quoted(fields[i]));
    }
    const double x = v[0] * metres_per(options_.x_unit);
    if (!x_.empty() && !(x > x_.back()))
      fail(line_no_, "distance must increase: " + quoted(fields[0]) + " follows " +
                         number_text(x_.back() / metres_per(options_.x_unit)) + " on line " +
                         std::to_string(lines_.back()));
    x_.push_back(x);
    z_.push_back(v[1] * metres_per(options_.z_unit));
    lines_.push_back(line_no_);
  }

  ProfileData finish() {
    if (x_.size() < kMinPoints)
      fail(0, "only " + std::to_string(x_.size()) + " points; a profile needs at least " +
                  std::to_string(kMinPoints));
    ProfileData d;
    d.source = name_;
    d.start_m = x_.front();
    const std::size_t n = x_.size();
    d.spacing_m = (x_.back() - x_.front()) / static_cast<double>(n - 1);
    const double typical_m = median_step();
    const std::size_t uneven = first_uneven_step(typical_m);
    if (uneven == 0) {
      d.height_m = std::move(z_);
      return d;
    }
    if (!options_.resample) {
      const double step = x_[uneven] - x_[uneven - 1];
      fail(lines_[uneven], "uneven spacing: step " + number_text(step) +
                               " m differs from the median step " + number_text(typical_m) +
                               " m by more than 1 % (" + options_.resample_hint + ")");
    }
    d.height_m = resampled(d.spacing_m);
    d.resampled = true;
    return d;
  }

  [[noreturn]] void fail(int line, const std::string& msg) const {
    throw InputError(name_, line, msg);
  }
  int line_no() const { return line_no_; }

 private:
  // The median, not the mean: one gap would move the mean off every other step.
  double median_step() const {
    std::vector<double> steps(x_.size() - 1);
    for (std::size_t i = 1; i < x_.size(); ++i) steps[i - 1] = x_[i] - x_[i - 1];
    const auto mid = steps.begin() + static_cast<long>(steps.size() / 2);
    std::nth_element(steps.begin(), mid, steps.end());
    return *mid;
  }

  // Index of the first step off `spacing_m` by more than the tolerance; 0 if none.
  std::size_t first_uneven_step(double spacing_m) const {
    for (std::size_t i = 1; i < x_.size(); ++i) {
      if (std::abs((x_[i] - x_[i - 1]) - spacing_m) > kSpacingTolerance * spacing_m) return i;
    }
    return 0;
  }

  // Linear interpolation onto as many even points as were read.
  std::vector<double> resampled(double spacing_m) const {
    std::vector<double> out(x_.size());
    std::size_t j = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
      const double x = std::min(x_.front() + static_cast<double>(i) * spacing_m, x_.back());
      while (j + 2 < x_.size() && x_[j + 1] < x) ++j;
      const double t = (x - x_[j]) / (x_[j + 1] - x_[j]);
      out[i] = z_[j] + t * (z_[j + 1] - z_[j]);
    }
    return out;
  }

  std::string name_;
  ProfileReadOptions options_;
  int line_no_ = 0;
  bool seen_header_ = false;
  std::vector<double> x_, z_;
  std::vector<int> lines_;  // source line of each point
};

}  // namespace

double metres_per(LengthUnit unit) {
  return unit == LengthUnit::kMetre ? 1.0 : 1e-3;
}

LengthUnit parse_length_unit(std::string_view text) {
  if (text == "m") return LengthUnit::kMetre;
  if (text == "mm") return LengthUnit::kMillimetre;
  throw std::invalid_argument("unit must be m or mm, got '" + std::string(text) + "'");
}

ProfileData parse_profile(std::string_view text, const std::string& name,
                          const ProfileReadOptions& options) {
  Reader reader(name, options);
  std::size_t pos = 0;
  while (pos < text.size()) {
    if (reader.line_no() % 4096 == 0) core::throw_if_stopped(options.stop, "reading the profile");
    const auto nl = text.find('\n', pos);
    const auto end = nl == std::string_view::npos ? text.size() : nl;
    if (end - pos > kMaxLineBytes)
      reader.fail(reader.line_no() + 1,
                  "line longer than " + std::to_string(kMaxLineBytes) + " bytes");
    reader.line(text.substr(pos, end - pos));
    pos = end + 1;
  }
  return reader.finish();
}

ProfileData read_profile(const std::string& path, const ProfileReadOptions& options) {
  Reader reader(path, options);
  auto too_long = [&] {
    reader.fail(reader.line_no() + 1,
                "line longer than " + std::to_string(kMaxLineBytes) + " bytes");
  };
  // Lines are taken as they arrive: a runaway line is refused at its limit, whatever the
  // size of the file, and memory holds the points, never the text.
  std::string pending;
  core::read_input_chunks(path, kMaxFileBytes, "the profile", std::size_t{1} << 16,
                          [&](std::string_view data) {
                            core::throw_if_stopped(options.stop, "reading the profile");
                            while (!data.empty()) {
                              const auto nl = data.find('\n');
                              const auto piece = data.substr(0, nl);
                              if (pending.size() + piece.size() > kMaxLineBytes) too_long();
                              if (nl == std::string_view::npos) {
                                pending.append(piece);
                                break;
                              }
                              if (pending.empty()) {
                                reader.line(piece);
                              } else {
                                pending.append(piece);
                                reader.line(pending);
                                pending.clear();
                              }
                              data.remove_prefix(nl + 1);
                            }
                          });
  if (!pending.empty()) reader.line(pending);
  return reader.finish();
}

}  // namespace washboard::profile
