#include "sim/traffic_clock.h"

#include <cassert>
#include <cmath>

namespace washboard::sim {

double patch_length_m(const Traffic& traffic, const Vehicle& vehicle) {
  if (traffic.patch_length_m > 0) return traffic.patch_length_m;
  return std::sqrt(vehicle.contact_area_m2 / (2.0 * traffic.axles_per_vehicle));
}

namespace {

// Σ share_i v_i / ℓ_i: tyre passes a second of loading time, per axle.
double passes_per_loading_s(const Traffic& traffic, const std::vector<VehicleClass>& classes) {
  double sum = 0;
  for (const VehicleClass& c : classes) {
    sum += c.share * c.vehicle.speed_m_s / patch_length_m(traffic, c.vehicle);
  }
  return sum;
}

std::vector<VehicleClass> one_class(const Vehicle& vehicle) {
  VehicleClass c;
  c.vehicle = vehicle;
  c.share = 1.0;
  return {c};
}

}  // namespace

double loading_s_per_day(const Traffic& traffic, const std::vector<VehicleClass>& classes) {
  assert(!classes.empty());
  return traffic.vehicles_per_day * traffic.axles_per_vehicle /
         passes_per_loading_s(traffic, classes);
}

double loading_s_per_day(const Traffic& traffic, const Vehicle& vehicle) {
  return loading_s_per_day(traffic, one_class(vehicle));
}

CalendarTime calendar_time(double loading_s, const Traffic& traffic,
                           const std::vector<VehicleClass>& classes) {
  return {loading_s, loading_s * passes_per_loading_s(traffic, classes),
          loading_s / loading_s_per_day(traffic, classes)};
}

CalendarTime calendar_time(double loading_s, const Traffic& traffic, const Vehicle& vehicle) {
  return calendar_time(loading_s, traffic, one_class(vehicle));
}

std::vector<std::pair<std::string, double>> grading_triggers(double depth_m,
                                                             double initial_amplitude_m) {
  return {{"depth", depth_m}, {"doubling", 2 * initial_amplitude_m}};
}

namespace {

// G at time t, linear between the outputs.
double amplitude_at(const std::vector<double>& t_s, const std::vector<double>& g_m, double t) {
  for (std::size_t i = 1; i < t_s.size(); ++i) {
    if (t <= t_s[i]) {
      const double w = (t - t_s[i - 1]) / (t_s[i] - t_s[i - 1]);
      return g_m[i - 1] + w * (g_m[i] - g_m[i - 1]);
    }
  }
  return g_m.back();
}

}  // namespace

TriggerTime time_to_amplitude(const std::vector<double>& t_s, const std::vector<double>& g_m,
                              double trigger_m) {
  assert(t_s.size() == g_m.size() && t_s.size() >= 2 && trigger_m > 0);
  TriggerTime r;
  r.trigger_m = trigger_m;
  r.final_amplitude_m = g_m.back();
  const double end = t_s.back();
  const double before = amplitude_at(t_s, g_m, 0.9 * end);
  const double g_end = r.final_amplitude_m;
  r.last_tenth_change = g_end > 0 ? (g_end - before) / g_end : 0;
  const double last = std::fabs(g_end - before), whole = std::fabs(g_end - g_m.front());
  r.saturated = last < kSaturatedShare * whole || last <= kUnresolvedChange * g_end;
  if (g_m[0] >= trigger_m) {
    r.reached = true;
    r.loading_s = 0;
    return r;
  }
  for (std::size_t i = 1; i < t_s.size(); ++i) {
    if (g_m[i] >= trigger_m) {
      const double w = (trigger_m - g_m[i - 1]) / (g_m[i] - g_m[i - 1]);
      r.reached = true;
      r.loading_s = t_s[i - 1] + w * (t_s[i] - t_s[i - 1]);
      return r;
    }
  }
  return r;
}

std::vector<double> shares_from_volumes(const Traffic& traffic,
                                        const std::vector<VehicleClass>& classes,
                                        const std::vector<double>& vehicles_per_day) {
  assert(classes.size() == vehicles_per_day.size() && !classes.empty());
  std::vector<double> loading(classes.size());
  double total = 0;
  for (std::size_t i = 0; i < classes.size(); ++i) {
    loading[i] = vehicles_per_day[i] * patch_length_m(traffic, classes[i].vehicle) /
                 classes[i].vehicle.speed_m_s;
    total += loading[i];
  }
  for (double& s : loading) s /= total;
  return loading;
}

std::vector<double> class_volumes(const Traffic& traffic,
                                  const std::vector<VehicleClass>& classes) {
  const double per_day = loading_s_per_day(traffic, classes);
  std::vector<double> out;
  for (const VehicleClass& c : classes) {
    out.push_back(c.share * per_day * c.vehicle.speed_m_s /
                  (traffic.axles_per_vehicle * patch_length_m(traffic, c.vehicle)));
  }
  return out;
}

CaseCalendar case_calendar(const Traffic& traffic, const std::vector<VehicleClass>& classes,
                           const std::vector<double>& t_s, const std::vector<double>& g_m,
                           const std::vector<std::pair<std::string, double>>& triggers) {
  CaseCalendar k;
  k.traffic = traffic;
  for (const VehicleClass& c : classes)
    k.patch_length_m.push_back(patch_length_m(traffic, c.vehicle));
  k.class_volumes = class_volumes(traffic, classes);
  k.loading_s_per_day = loading_s_per_day(traffic, classes);
  for (double t : t_s) k.outputs.push_back(calendar_time(t, traffic, classes));
  for (const auto& [name, amplitude_m] : triggers) {
    NamedTrigger n{name, time_to_amplitude(t_s, g_m, amplitude_m), {}};
    if (n.time.reached) n.at = calendar_time(n.time.loading_s, traffic, classes);
    k.triggers.push_back(n);
  }
  return k;
}

}  // namespace washboard::sim
