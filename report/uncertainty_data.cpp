#include "report/uncertainty_data.h"

#include "core/number_text.h"

namespace washboard::report {
namespace {

std::string sci(double v) {
  return core::formatted("%.10g", v);
}

}  // namespace

std::string uncertainty_csv(const Uncertainty& u) {
  std::string csv =
      "method,wavelength_m,damping_kg_s,point_phase,samples,failed,p_corrugated,se_corrugated,"
      "p_flattened,se_flattened,p_marginal,se_marginal\n";
  for (const UncertaintyMethod& m : u.methods) {
    if (m.outcome.failed) continue;
    const std::size_t nb = u.axis_values[1].size();
    for (std::size_t k = 0; k < m.point.size(); ++k) {
      const int ran = m.samples - m.failed[k];
      csv += m.method + "," + sci(u.axis_values[0][k / nb]) + "," + sci(u.axis_values[1][k % nb]) +
             "," + sim::to_string(m.point[k]) + "," + std::to_string(m.samples) + "," +
             std::to_string(m.failed[k]);
      for (int i = 0; i < 3; ++i) {
        const Probability p = probability(m.cells[k][i], ran);
        csv += "," + sci(p.p) + "," + sci(p.se);
      }
      csv += "\n";
    }
  }
  return csv;
}

nlohmann::json uncertainty_document(const Uncertainty& u) {
  using nlohmann::json;
  auto probabilities = [](const std::array<int, 3>& counts, int ran) {
    json j;
    const char* names[3] = {"corrugated", "flattened", "marginal"};
    for (int i = 0; i < 3; ++i) {
      const Probability p = probability(counts[i], ran);
      j[names[i]] = {{"count", counts[i]},
                     {"p", ran > 0 ? json(p.p) : json(nullptr)},
                     {"se", ran > 0 ? json(p.se) : json(nullptr)}};
    }
    return j;
  };
  json methods = json::array();
  for (const UncertaintyMethod& m : u.methods) {
    json jm{{"method", m.method}, {"samples", m.samples}};
    if (m.outcome.failed) {
      jm["status"] = "failed";
      jm["message"] = m.outcome.message;
      methods.push_back(jm);
      continue;
    }
    jm["status"] = "ok";
    json cases = json::array();
    for (const UncertainCase& c : m.cases) {
      const int ran = static_cast<int>(c.growth_ratios.size());
      cases.push_back({{"case", c.name},
                       {"wavelength_m", c.wavelength_m},
                       {"damping_kg_s", c.damping_kg_s},
                       {"point_phase", sim::to_string(c.point_phase)},
                       {"point_growth_ratio", c.point_growth_ratio},
                       {"growth_ratios", c.growth_ratios},
                       {"failed", c.failed},
                       {"phases", probabilities(c.counts, ran)}});
    }
    jm["cases"] = cases;
    json cells = json::array();
    const std::size_t nb = u.axis_values[1].size();
    for (std::size_t k = 0; k < m.point.size(); ++k) {
      cells.push_back({{"wavelength_m", u.axis_values[0][k / nb]},
                       {"damping_kg_s", u.axis_values[1][k % nb]},
                       {"point_phase", sim::to_string(m.point[k])},
                       {"failed", m.failed[k]},
                       {"phases", probabilities(m.cells[k], m.samples - m.failed[k])}});
    }
    jm["cells"] = cells;
    methods.push_back(jm);
  }
  json j{{"source", u.source},
         {"seed", u.seed},
         {"samples", u.samples},
         {"solver", sim::to_string(u.method)},
         {"softness_argument", reading_name(u.reading)},
         {"axes", {{"wavelength_m", u.axis_values[0]}, {"damping_kg_s", u.axis_values[1]}}},
         {"standard_error", "binomial: sqrt(p (1 - p) / n), n the samples that ran"},
         {"methods", methods}};
  return j;
}

std::string uncertainty_json(const Uncertainty& u) {
  return uncertainty_document(u).dump(1) + "\n";
}

}  // namespace washboard::report
