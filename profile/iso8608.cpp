#include "profile/iso8608.h"

#include <cmath>
#include <cstdio>

#include "core/number_text.h"

namespace washboard::profile {

namespace {

constexpr int kClasses = 8;

std::string text(double v) {
  return core::formatted("%.4g", v);
}

}  // namespace

double iso_class_centre_m3(int index) {
  return 16e-6 * std::pow(4.0, index);
}

double iso_class_lower_m3(int index) {
  return index == 0 ? 0.0 : 8e-6 * std::pow(4.0, index);
}

double iso_class_upper_m3(int index) {
  return index == kClasses - 1 ? INFINITY : 32e-6 * std::pow(4.0, index);
}

std::string iso_class_letter(int index) {
  return std::string(1, static_cast<char>('A' + index));
}

int iso_class_index(double gd_n0_m3) {
  int i = 0;
  while (i < kClasses - 1 && gd_n0_m3 >= iso_class_upper_m3(i)) ++i;
  return i;
}

IsoClassResult iso8608_class(const Spectrum& s) {
  IsoClassResult r;
  const auto& n = s.n_cycles_per_m;
  if (n.empty() || n.front() > kIsoFitLow_cycles_per_m) {
    const double needed_m = 1 / kIsoFitLow_cycles_per_m;
    r.reason = "the spectrum starts at n = " + (n.empty() ? std::string("?") : text(n.front())) +
               " cycles/m (segment " + text(1 / s.bin_cycles_per_m) +
               " m); fitting about n0 = " + text(kIsoN0_cycles_per_m) +
               " cycles/m needs n0/2 = " + text(kIsoFitLow_cycles_per_m) + ", a " +
               (s.hann ? "segment" : "loop") + " of at least " + text(needed_m) + " m";
    return r;
  }
  if (n.back() < kIsoFitHigh_cycles_per_m) {
    r.reason = "the spectrum ends at n = " + text(n.back()) + " cycles/m (spacing " +
               text(0.5 / n.back()) +
               " m); fitting about n0 needs 2 n0 = " + text(kIsoFitHigh_cycles_per_m) +
               " cycles/m, a spacing of at most " + text(0.5 / kIsoFitHigh_cycles_per_m) + " m";
    return r;
  }
  double sum_log = 0;
  int bins = 0;
  for (std::size_t k = 0; k < n.size(); ++k) {
    if (n[k] < kIsoFitLow_cycles_per_m || n[k] > kIsoFitHigh_cycles_per_m) continue;
    if (!(s.gd_m3[k] > 0)) continue;
    sum_log += std::log(s.gd_m3[k] * std::pow(n[k] / kIsoN0_cycles_per_m, kIsoWaviness));
    ++bins;
  }
  if (bins < kIsoMinFitBins) {
    r.reason = "only " + std::to_string(bins) +
               " spectrum bins with Gd > 0 between n0/2 and 2 n0 (need " +
               std::to_string(kIsoMinFitBins) + "): the segment is too short";
    return r;
  }
  r.gd_n0_m3 = std::exp(sum_log / bins);
  r.class_index = iso_class_index(*r.gd_n0_m3);
  return r;
}

}  // namespace washboard::profile
