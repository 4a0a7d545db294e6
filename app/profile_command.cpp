#include "app/profile_command.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "core/atomic_file.h"
#include "core/interrupt.h"
#include "core/number_text.h"
#include "core/owned_files.h"
#include "render/figures.h"

namespace washboard::app {
namespace fs = std::filesystem;

namespace {

bool parse_number(std::string_view s, double& out) {
  return core::parse_double(s, out) == core::ParseStatus::kOk;
}

// A curve drawn at most this many points across: every column of the figure shows the lowest
// and the highest of the samples it covers, so no bump is lost.
constexpr std::size_t kDrawnColumns = 2000;

// Samples 0 … n-1 at (x(i), y(i)), in columns column(i) that do not decrease with i: each
// column's lowest and highest sample, in their order.
template <class X, class Y, class Column>
render::XYSeries lowest_and_highest(std::size_t n, X x, Y y, Column column) {
  render::XYSeries s;
  for (std::size_t b = 0; b < n;) {
    std::size_t e = b + 1;
    const auto here = column(b);
    while (e < n && column(e) == here) ++e;
    std::size_t low = b, high = b;
    for (std::size_t i = b; i < e; ++i) {
      if (y(i) < y(low)) low = i;
      if (y(i) > y(high)) high = i;
    }
    for (const std::size_t i : {std::min(low, high), std::max(low, high)}) {
      s.x.push_back(x(i));
      s.y.push_back(y(i));
      if (low == high) break;
    }
    b = e;
  }
  return s;
}

// The profile in mm, in columns even in x.
render::XYSeries drawn_profile(const profile::ProfileData& data) {
  const std::size_t n = data.height_m.size();
  const std::size_t per = std::max<std::size_t>(1, n / kDrawnColumns);
  return lowest_and_highest(
      n, [&](std::size_t i) { return data.start_m + static_cast<double>(i) * data.spacing_m; },
      [&](std::size_t i) { return 1e3 * data.height_m[i]; },
      [per](std::size_t i) { return i / per; });
}

// The PSD in columns even on its logarithmic axis: a long profile's 262 144 bins took 4 s to
// draw, and a figure cannot show more (its bins are even in n, so most fall in the top decade).
render::XYSeries drawn_psd(const profile::Spectrum& psd) {
  const std::vector<double>& n = psd.n_cycles_per_m;
  const std::vector<double>& g = psd.gd_m3;
  const double lo = std::log(n.front()), span = std::log(n.back()) - lo;
  return lowest_and_highest(
      n.size(), [&](std::size_t i) { return n[i]; }, [&](std::size_t i) { return g[i]; },
      [&](std::size_t i) {
        return span > 0 ? static_cast<long>((std::log(n[i]) - lo) / span * kDrawnColumns) : 0L;
      });
}

render::Figure psd_figure(const profile::ProfileAnalysis& a) {
  render::LogLogBandsData d;
  const render::XYSeries drawn = drawn_psd(a.psd);
  d.line = {a.periodic ? "periodogram (loop)" : "Welch (Hann, 50 % overlap)", drawn.x, drawn.y};
  d.x_label = "Spatial frequency n [cycles m^{-1}]";
  d.y_label = "G_{d}(n) [m^{3}]";
  d.bands_label = "ISO 8608 classes A\xE2\x80\x93H";
  const double n_lo = a.psd.n_cycles_per_m.front() / 2, n_hi = a.psd.n_cycles_per_m.back() * 2;
  for (int i = 0; i < 8; ++i) {
    // Class i between its bounds, Gd(n0) (n / n0)^-2 (A drawn from half its centre).
    const double lo = i == 0 ? profile::iso_class_centre_m3(0) / 2 : profile::iso_class_lower_m3(i);
    const double hi = i == 7 ? profile::iso_class_centre_m3(7) * 2 : profile::iso_class_upper_m3(i);
    auto at = [&](double gd_n0, double n) {
      return gd_n0 * std::pow(n / profile::kIsoN0_cycles_per_m, -profile::kIsoWaviness);
    };
    d.bands.push_back({profile::iso_class_letter(i),
                       {n_lo, n_hi},
                       {at(lo, n_lo), at(lo, n_hi)},
                       {at(hi, n_lo), at(hi, n_hi)}});
  }
  if (a.dominant.peak)
    d.marks.push_back(
        {a.dominant.peak->n_cycles_per_m,
         "dominant \\lambda = " + core::formatted("%.3g", a.dominant.peak->wavelength_m) + " m"});
  return render::loglog_bands_figure(d);
}

// An output file that is the data file would lose the data.
void refuse_overwriting_data(const std::string& data_file, const std::string& output) {
  std::error_code ec;
  if (fs::equivalent(data_file, output, ec))
    throw std::invalid_argument(output + ": is the data file (--data); choose another --out");
}

}  // namespace

void parse_band(const std::string& band, profile::AnalysisOptions& options) {
  const auto comma = band.find(',');
  double lo = 0, hi = 0;
  if (comma == std::string::npos || !parse_number(std::string_view(band).substr(0, comma), lo) ||
      !parse_number(std::string_view(band).substr(comma + 1), hi) || !std::isfinite(lo) ||
      !std::isfinite(hi) || !(lo > 0) || !(hi > lo))
    throw std::invalid_argument("--band must be MIN_M,MAX_M with 0 < MIN_M < MAX_M (got '" + band +
                                "')");
  options.band_min_m = lo;
  options.band_max_m = hi;
}

ProfileOutcome run_profile_command(ProfileCommandOptions o) {
  const fs::path dir(o.out_dir);
  const std::vector<std::string> paths = {
      (dir / "profile.json").string(), (dir / "profile.png").string(), (dir / "psd.png").string()};
  for (const std::string& path : paths) refuse_overwriting_data(o.data_file, path);
  core::check_outputs(paths, core::OutputKind::kChosenName);
  o.read.stop = o.analysis.stop = &core::interrupt_flag();
  const profile::ProfileData data = profile::read_profile(o.data_file, o.read);
  const profile::ProfileAnalysis a = profile::analyse_profile(data, o.analysis);
  if (o.warn) {
    for (const std::string& w : a.warnings) o.warn(w);
  }
  const std::string json = profile::to_json_text(a);
  render::LinePlotData p;
  p.line = drawn_profile(data);
  p.x_label = "Distance x [m]";
  p.y_label = a.periodic ? "Height [mm] (loop)" : "Height [mm]";
  const std::string profile_png =
      render::line_plot_figure(p).render().png_bytes("washboard profile: " + o.data_file);
  core::throw_if_interrupted();
  const std::string psd_png =
      psd_figure(a).render().png_bytes("washboard profile PSD: " + o.data_file);
  core::throw_if_interrupted();
  const core::NewDirectoryGuard new_directory(o.out_dir);
  core::write_outputs({{paths[0], json}, {paths[1], profile_png}, {paths[2], psd_png}},
                      core::OutputKind::kChosenName);
  ProfileOutcome outcome{paths, {}};
  if (!a.whole_reason.empty()) outcome.note = a.whole_reason;
  return outcome;
}

}  // namespace washboard::app
