// The traffic clock (docs/model.md §2.10): from the model's time to tyre passes and calendar
// days. The model keeps a tyre on every point of the road at every moment (the paper, §5), so
// its time is loading time; a real point is loaded only while a tyre patch crosses it, for
// patch / v seconds a tyre. A day of traffic therefore gives each point of a wheel path
//
//     L_day = N · a · ℓ / v      [s of loading a day]
//
// (N vehicles a day, a axles each, patch length ℓ, speed v), and a run's time t is t / L_day
// days and t · v / ℓ tyre passes. No recovery between passes, no weather, no hysteresis: the
// paper's own caveats, which the clock inherits.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "sim/parameters.h"

namespace washboard::sim {

// How often the road is loaded. Defaults: the paper's §5 example (ten vehicles an hour) on
// its four-wheeled car.
struct Traffic {
  // Vehicles a day over the road, in (0, 10⁶]. Default 240: ten an hour.
  double vehicles_per_day = 240.0;
  // Axles a vehicle has, 1 to 20: each puts one tyre patch over a point of a wheel path.
  // Default 2 (the paper's example counts one patch a vehicle: 0.2 s an hour, half of this).
  int axles_per_vehicle = 2;
  // One tyre's patch along the road [m], in (0, 10]; 0 (default): the contact area S as 2a
  // square patches, ℓ = sqrt(S / (2a)): 20 cm for the paper's 0.16 m² on two axles.
  double patch_length_m = 0.0;
};

// ℓ [m]: the configured length, or the contact area's square patch.
double patch_length_m(const Traffic& traffic, const Vehicle& vehicle);

// L_day [s]: the loading a day of traffic gives each point of a wheel path.
double loading_s_per_day(const Traffic& traffic, const Vehicle& vehicle);

// Mixed traffic: the classes share the loading time (VehicleClass::share), N vehicles a day in
// all. Class i's n_i vehicles give n_i a ℓ_i / v_i = share_i L_day with Σ n_i = N, so
// L_day = N / Σ (share_i v_i / (a ℓ_i)). One class of share 1 is the one-vehicle clock.
double loading_s_per_day(const Traffic& traffic, const std::vector<VehicleClass>& classes);

// A run's time as the road sees it.
struct CalendarTime {
  double loading_s = 0;  // the model's time
  double passes = 0;     // tyre passes over a point of a wheel path: loading_s / (ℓ / v)
  double days = 0;       // loading_s / L_day
};

CalendarTime calendar_time(double loading_s, const Traffic& traffic, const Vehicle& vehicle);
// Mixed traffic: passes of every class's tyres, t Σ share_i v_i / ℓ_i; days t / L_day.
CalendarTime calendar_time(double loading_s, const Traffic& traffic,
                           const std::vector<VehicleClass>& classes);

// When the amplitude G(t) = max H − min H first reaches a trigger.
struct TriggerTime {
  double trigger_m = 0;          // the amplitude sought
  bool reached = false;          // G reached it within the run
  double loading_s = -1;         // first time G ≥ trigger (linear between outputs); -1 if not
  double final_amplitude_m = 0;  // G(T)
  // (G(T) − G(0.9 T)) / G(T): the trend over the last tenth of the run.
  double last_tenth_change = 0;
  // The last tenth changed G by less than kSaturatedShare of the whole run's change (a tenth
  // of what a steady trend would give it), or by less than the step control resolves.
  bool saturated = false;
};

// A steady trend gives the last tenth of a run a tenth of its change; saturated is a tenth
// of that.
inline constexpr double kSaturatedShare = 0.01;
// Changes of G below this relative size are within the solvers' tolerance (solver.rtol =
// 10⁻⁶ by default): no trend at all.
inline constexpr double kUnresolvedChange = 1e-6;

// The triggers every case is read against (docs/model.md §2.10): "depth", the configured
// grading depth, and "doubling", 2 G(0).
std::vector<std::pair<std::string, double>> grading_triggers(double depth_m,
                                                             double initial_amplitude_m);

// t_s increasing from 0 and G on it (CaseResult::t_s, amplitude_m), at least two points.
TriggerTime time_to_amplitude(const std::vector<double>& t_s, const std::vector<double>& g_m,
                              double trigger_m);

// Mixed traffic given by volumes ([[vehicle]] vehicles_per_day; docs/model.md §2.10): class
// i's n_i vehicles a day load a point for n_i a ℓ_i / v_i seconds, so its share of the
// loading time is s_i = (n_i ℓ_i / v_i) / Σ_j (n_j ℓ_j / v_j) (a cancels) and N = Σ n_i:
// with these shares the clock's L_day = N a / Σ s_i v_i / ℓ_i is Σ n_i a ℓ_i / v_i, each
// class's own volume. `vehicles_per_day` holds n_i, one per class; `classes` their vehicles.
std::vector<double> shares_from_volumes(const Traffic& traffic,
                                        const std::vector<VehicleClass>& classes,
                                        const std::vector<double>& vehicles_per_day);

// The volume each class's share implies at the traffic's N: n_i = s_i L_day v_i / (a ℓ_i),
// which sums to N; the inverse of shares_from_volumes.
std::vector<double> class_volumes(const Traffic& traffic, const std::vector<VehicleClass>& classes);

// One trigger of a run (grading_triggers' names), and when it was reached in calendar time
// (meaningful only when time.reached).
struct NamedTrigger {
  std::string name;
  TriggerTime time;
  CalendarTime at;
};

// A run read by the clock whole: what a case file's `calendar` holds and `washboard sim`'s
// summary line says (sim/case_json.h calendar_to_json).
struct CaseCalendar {
  Traffic traffic;
  std::vector<double> patch_length_m;  // per class
  std::vector<double> class_volumes;   // per class, vehicles a day (class_volumes())
  double loading_s_per_day = 0;        // L_day
  std::vector<CalendarTime> outputs;   // one per t_s
  std::vector<NamedTrigger> triggers;  // in the order asked
};

// t_s and g_m as time_to_amplitude's; `triggers` as grading_triggers gives them.
CaseCalendar case_calendar(const Traffic& traffic, const std::vector<VehicleClass>& classes,
                           const std::vector<double>& t_s, const std::vector<double>& g_m,
                           const std::vector<std::pair<std::string, double>>& triggers);

}  // namespace washboard::sim
