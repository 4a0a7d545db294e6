#include "sim/sweep_parameters.h"

#include <cmath>
#include <stdexcept>

namespace washboard::sim {

const std::vector<SweepParameter>& sweep_parameters() {
  static const std::vector<SweepParameter> parameters = {
      {"wavelength_m", true, [](Vehicle&, Road&, Case& c) { return &c.wavelength_m; }, nullptr},
      {"damping_kg_s", false, [](Vehicle&, Road&, Case& c) { return &c.damping_kg_s; },
       [](VehicleClass& k) { return &k.damping_kg_s; }},
      {"speed_m_s", true, [](Vehicle& v, Road&, Case&) { return &v.speed_m_s; },
       [](VehicleClass& k) { return &k.vehicle.speed_m_s; }},
      {"omega0_rad_s", true, [](Vehicle& v, Road&, Case&) { return &v.omega0_rad_s; },
       [](VehicleClass& k) { return &k.vehicle.omega0_rad_s; }},
      {"mass_kg", true, [](Vehicle& v, Road&, Case&) { return &v.mass_kg; },
       [](VehicleClass& k) { return &k.vehicle.mass_kg; }},
      {"contact_area_m2", true, [](Vehicle& v, Road&, Case&) { return &v.contact_area_m2; },
       [](VehicleClass& k) { return &k.vehicle.contact_area_m2; }},
      {"initial_amplitude_m", false,
       [](Vehicle&, Road& r, Case&) { return &r.initial_amplitude_m; }, nullptr},
      {"share", false, nullptr, [](VehicleClass& k) { return &k.share; }},
  };
  return parameters;
}

std::vector<double> spaced_values(double from, double to, long long count, bool log) {
  std::vector<double> values;
  for (long long i = 0; i < count; ++i) {
    const double f = count == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(count - 1);
    values.push_back(log ? std::exp(std::log(from) + f * (std::log(to) - std::log(from)))
                         : from + f * (to - from));
  }
  if (count > 0) {
    values.front() = from;
    values.back() = to;
  }
  return values;
}

const SweepParameter& sweep_parameter(const std::string& name) {
  for (const auto& p : sweep_parameters()) {
    if (name == p.name) return p;
  }
  throw std::invalid_argument("sweep: unknown parameter '" + name + "'");
}

AxisCheck check_sweep_axis(const SweepAxis& axis, const std::vector<SweepClassName>& traffic) {
  const SweepParameter& p = sweep_parameter(axis.parameter);
  AxisCheck out;
  const auto fails = [&](AxisProblem problem) {
    out.problem = problem;
    return out;
  };
  if (axis.vehicle_class.empty()) return p.field ? out : fails(AxisProblem::kNeedsClass);
  if (!p.class_field) return fails(AxisProblem::kNotClassField);
  if (traffic.empty()) return fails(AxisProblem::kNoClasses);
  std::size_t members = 0;
  bool group = false;
  for (const SweepClassName& k : traffic) {
    const bool in_group = !k.group.empty() && k.group == axis.vehicle_class;
    members += k.name == axis.vehicle_class || in_group;
    group = group || in_group;
  }
  if (members == 0) return fails(AxisProblem::kNoSuchClass);
  if (group && axis.parameter == "speed_m_s") return fails(AxisProblem::kGroupSpeed);
  if (axis.parameter != "share") return out;
  if (members == traffic.size()) return fails(AxisProblem::kShareWithoutOthers);
  for (double v : axis.values) {
    if (!(v >= 0 && v <= 1)) {
      out.value = v;
      return fails(AxisProblem::kShareOutOfRange);
    }
  }
  return out;
}

}  // namespace washboard::sim
