#include "render_samples/render_samples.h"

#include <cmath>

#include "core/physical_constants.h"
#include "render/error.h"

namespace washboard::render {
namespace {

const double kMasses[] = {0.4, 0.8, 1.6, 3.2, 6.4};
const double kTimes[] = {6,   9,    15,   30,   60,   90,   120,  180,   300,  420,
                         600, 1200, 1800, 2400, 3600, 5400, 7200, 10800, 21600};

std::string mass_label(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "M = %.1f kg", m);
  return buf;
}

double settlement(double m, double t) {
  const double primary = -(3 + 2.2 * std::log2(m / 0.4)) * (1 - std::exp(-t / 300.0));
  return primary - 0.35 * std::log10(1 + t / 600.0) * (1 + 0.2 * m);
}

}  // namespace

std::vector<SampleFigure> sample_figures(const FigureSize& size) {
  std::vector<SampleFigure> out;
  {
    ConsolidationData d;
    d.x_label = "Elapsed time t [s]";
    d.y_label = "Settlement \\delta H [mm]";
    for (double m : kMasses) {
      XYSeries s{mass_label(m), {}, {}};
      for (double t : kTimes) s.x.push_back(t), s.y.push_back(settlement(m, t));
      d.loads.push_back(s);
    }
    out.push_back({"consolidation", consolidation_figure(d, size)});
  }
  {
    SoftnessData d;
    d.x_label = "\\delta H [mm]";
    d.y_label = "c [m Pa^{-1} s^{-1}]";
    for (double m : kMasses) {
      XYSeries s{mass_label(m), {}, {}};
      const double p = m * core::kStandardGravity_m_s2 / (3.14159265 * 0.03 * 0.03);
      double t0 = 0, h0 = 0;
      for (double t : kTimes) {
        const double h1 = settlement(m, t);
        s.x.push_back((h0 + h1) / 2);
        s.y.push_back(-(h1 - h0) * 1e-3 / ((t - t0) * p));
        t0 = t, h0 = h1;
      }
      d.loads.push_back(s);
    }
    d.fitted = {{"asymptotes (6.4 kg)", 0.17, -9.0, -9.5, -1.0}, {"", 2.5, 12.0, -11.7, -8.3}};
    d.vehicle = {{"vehicle (M = 1000 kg)", 0.09, -8.64, -9.4, 0}, {"", 3.92, 26.7, -10.3, -9.1}};
    out.push_back({"softness", softness_figure(d, size)});
  }
  {
    PLawData d;
    d.x_label = "P [kPa]";
    d.vehicle_label = "vehicle";
    const char* names[] = {"\\alpha [mm^{-1}]", "\\beta [mm^{-1}]", "\\gamma_\\alpha",
                           "\\gamma_\\beta"};
    const double c0[] = {0.5, 2.0, -8.0, 10.0}, c1[] = {-0.04, 0.12, -0.05, 0.9},
                 c2[] = {0.0012, -0.002, 0.0004, -0.01};
    for (int k = 0; k < 4; ++k) {
      PLawPanel pp;
      pp.y_label = names[k];
      for (int i = 0; i < 5; ++i) {
        const double p =
            kMasses[i] * core::kStandardGravity_m_s2 / (3.14159265 * 0.03 * 0.03) / 1000;
        const double wobble = (i % 2 ? 1 : -1) * 0.04 * std::abs(c0[k]);
        pp.p.push_back(p);
        pp.value.push_back(c0[k] + c1[k] * p + c2[k] * p * p + wobble +
                           (i == 0 ? 0.3 * std::abs(c0[k]) : 0));
        pp.sigma.push_back(0.05 * std::abs(c0[k]) + 0.01);
        pp.excluded.push_back(i == 0);
      }
      for (int i = 0; i <= 60; ++i) {
        const double p = 1 + 60.0 * i / 60;
        const double v = c0[k] + c1[k] * p + c2[k] * p * p,
                     e = 0.03 * std::abs(c0[k]) * (1 + 0.05 * p);
        pp.fit_p.push_back(p), pp.fit_value.push_back(v), pp.fit_lo.push_back(v - e),
            pp.fit_hi.push_back(v + e);
      }
      pp.vehicle_p = 61.29;
      pp.vehicle_value = c0[k] + c1[k] * 61.29 + c2[k] * 61.29 * 61.29;
      pp.vehicle_sigma = 0.1 * std::abs(c0[k]);
      d.panels.push_back(pp);
    }
    out.push_back({"plaws", plaw_figure(d, size)});
  }
  for (int shaded = 0; shaded < 2; ++shaded) {
    PhaseData d;
    for (int i = 0; i < 13; ++i) d.x_centres.push_back(std::pow(10.0, 4 + i / 6.0));
    for (int j = 0; j < 10; ++j) d.y_centres.push_back(0.2 + 0.1 * j);
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 13; ++i) {
        const double b = d.x_centres[i], lam = d.y_centres[j];
        const double g = std::log10(6e4 * lam / b);  // signed distance from a made-up boundary
        // A fourth category along the band's edge, as the report's undetermined cells.
        d.category.push_back(std::abs(g) < 0.06 ? 2 : std::abs(g) < 0.1 ? 3 : g > 0 ? 0 : 1);
        if (shaded) d.shade.push_back(g * 2);
      }
    d.category_labels = {"corrugated", "flattened", "marginal", "undetermined"};
    if (shaded) {
      d.shade_limit = 0.5;  // the values beyond saturate
      d.lines = {{0.55, "n = 1"}, {0.95, "n = 2"}};
    }
    d.shade_label = "log_{10} growth ratio";
    d.x_label = "Damping b [kg s^{-1}]";
    d.y_label = "Wavelength \\lambda [m]";
    d.marks = {{2.0e4, 1.0, "b = 2.0\\times10^4"}, {1.0e5, 1.0, "b = 1.0\\times10^5"}};
    out.push_back({shaded ? "phase_shaded" : "phase", phase_figure(d, size)});
  }
  {
    ProfileData d;
    d.x_label = "x [m]";
    d.y_label = "Height [mm]";
    d.h_label = "H (road)";
    d.z_label = "Z (vehicle)";
    const double times[] = {0, 600, 1800};
    const char* titles[] = {"t = 0", "t = 10 min", "t = 30 min"};
    for (int k = 0; k < 3; ++k) {
      ProfileSnapshot s{titles[k], {}, {}, {}};
      for (int i = 0; i <= 128; ++i) {
        const double x = i / 128.0, ph = 2 * 3.14159265 * x;
        const double a = 10 * (1 + times[k] / 1800.0);
        s.x.push_back(x);
        s.h.push_back(a * std::sin(ph) - 2 * k);
        s.z.push_back(a * 0.8 * std::sin(ph - 0.6 + 0.2 * k) - 2 * k + 3);
      }
      d.snapshots.push_back(s);
    }
    out.push_back({"profiles", profile_figure(d, size)});
  }
  {
    AmplitudeData d;
    d.x_label = "t [s]";
    d.y_label = "G(t) [m]";
    const double rates[] = {4e-4, -6e-4, 1e-4};
    const char* labels[] = {"\\lambda = 1.0 m, b = 2.0\\times10^4 kg/s",
                            "\\lambda = 1.0 m, b = 1.0\\times10^5 kg/s",
                            "\\lambda = 0.5 m, b = 5.0\\times10^4 kg/s"};
    for (int k = 0; k < 3; ++k) {
      XYSeries s{labels[k], {}, {}};
      for (int i = 0; i <= 120; ++i)
        s.x.push_back(30.0 * i), s.y.push_back(0.01 * std::exp(rates[k] * 30.0 * i));
      d.series.push_back(s);
    }
    out.push_back({"amplitude", amplitude_figure(d, size)});
  }
  {
    ComparisonData d;
    d.x_label = "Wavenumber k [m^{-1}]";
    d.y_label = "Growth rate \\sigma [s^{-1}]";
    d.measured.label = "numerical";
    d.analytic.label = "linear theory";
    for (int i = 0; i <= 200; ++i) {
      const double k = 1 + 30.0 * i / 200;
      d.analytic.x.push_back(k), d.analytic.y.push_back(1e-3 * k * std::exp(-k / 8) - 2e-4);
    }
    for (int i = 0; i < 12; ++i) {
      const double k = 2 + 2.5 * i;
      d.measured.x.push_back(k),
          d.measured.y.push_back(1e-3 * k * std::exp(-k / 8) - 2e-4 + 3e-5 * std::sin(i));
    }
    out.push_back({"comparison", comparison_figure(d, size)});
  }
  {
    SolverComparisonData d;
    d.x_label = "x [m]";
    d.difference_label = "(b \xE2\x88\x92 a) / max|a|";
    d.a_label = "MacCormack";
    d.b_label = "Heun-central";
    d.y_label = "H [mm]";
    for (int i = 0; i <= 128; ++i) {
      const double x = i / 128.0;
      d.x.push_back(x);
      d.a.push_back(10 * std::sin(6.2831853 * x));
      d.b.push_back(10 * std::sin(6.2831853 * x - 0.01) + 0.05 * std::sin(18.85 * x));
    }
    out.push_back({"solver_comparison", solver_comparison_figure(d, size)});
  }
  {
    LinePlotData d;
    d.x_label = "x [m]";
    d.y_label = "Height [mm]";
    for (int i = 0; i <= 400; ++i) {
      const double x = 0.25 * i;
      d.line.x.push_back(x);
      d.line.y.push_back(8 * std::sin(6.2831853 * x / 0.7) + 30 * std::sin(x / 9));
    }
    out.push_back({"line_plot", line_plot_figure(d, size)});
  }
  {
    LogLogBandsData d;
    d.x_label = "n [cycles m^{-1}]";
    d.y_label = "G_{d} [m^{3}]";
    d.bands_label = "bands";
    d.line.label = "spectrum";
    for (int i = 0; i <= 300; ++i) {
      const double n = 0.01 * std::pow(10.0, i / 100.0);
      d.line.x.push_back(n);
      d.line.y.push_back(3e-6 / (n * n) * (1 + 0.3 * std::sin(i)) +
                         (std::abs(n - 1.4) < 0.02 ? 1e-4 : 0));
    }
    for (int b = 0; b < 4; ++b) {
      const double lo = 1e-7 * std::pow(4.0, 2 * b), hi = lo * 4;
      d.bands.push_back({std::string(1, char('A' + b)),
                         {0.005, 20},
                         {lo * 400, lo / 40000},
                         {hi * 400, hi / 40000}});
    }
    d.marks.push_back({1.4, "peak"});
    out.push_back({"loglog_bands", loglog_bands_figure(d, size)});
  }
  return out;
}

std::vector<std::string> sample_names() {
  std::vector<std::string> names;
  for (auto& s : sample_figures({640, 480, 0})) names.push_back(s.name);
  names.push_back("spring_mass_sketch");
  return names;
}

Image render_sample(const std::string& name, const FigureSize& size) {
  if (name == "spring_mass_sketch") return spring_mass_sketch(size);
  for (auto& s : sample_figures(size))
    if (s.name == name) return s.figure.render();
  throw RenderError("no sample figure named " + name);
}

}  // namespace washboard::render
