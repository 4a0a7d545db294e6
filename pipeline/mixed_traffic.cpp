#include "pipeline/mixed_traffic.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <utility>

#include "app/budget.h"
#include "app/softness.h"
#include "core/interrupt.h"
#include "core/task_pool.h"
#include "sim/solver.h"

namespace washboard::app {

namespace {

// The method's law at `pressure_Pa` from its P-laws (alpha, beta, gamma_a, gamma_b).
sim::SoftnessLaw law_at(const fit::MethodResult& m, double pressure_Pa) {
  double v[4];
  for (int i = 0; i < 4; ++i) v[i] = fit::evaluate(m.plaws[i], pressure_Pa).value;
  return {v[0], v[1], v[2], v[3]};
}

// The smallest and largest pressures of the loads the P-laws were fitted to (not excluded).
std::pair<double, double> fitted_range_Pa(const fit::MethodResult& m) {
  double min = HUGE_VAL, max = 0;
  for (const fit::LoadResult& l : m.loads) {
    if (l.excluded) continue;
    min = std::min(min, l.pressure_Pa);
    max = std::max(max, l.pressure_Pa);
  }
  return {min, max};
}

}  // namespace

void stage_mixed_traffic(report::Facts& data, const Config& config, int jobs) {
  const MixedTrafficConfig& mc = config.mixed_traffic;
  if (!mc.enabled) return;
  report::MixedTraffic& t = data.traffic;
  t.ran = true;
  t.heavy_name = mc.name;
  t.heavy = mc.heavy;
  t.heavy_damping_kg_s = mc.damping_kg_s;
  t.shares = mc.shares;
  t.method = config.sweep.method;
  t.car_pressure_Pa = contact_pressure_Pa(config.vehicle);
  t.heavy_pressure_Pa = contact_pressure_Pa(mc.heavy);
  t.paper_factor = paper_extrapolation_factor();
  t.far_limit = kFarExtrapolation;
  for (const sim::Case& c : config.cases) t.case_names.push_back(c.name);
  sim::SolverOptions solver = config.solver;
  solver.method = config.sweep.method;

  for (const fit::MethodResult& m : data.fit.methods) {
    if (m.status != "ok") continue;
    report::TrafficMethod tm;
    tm.method = m.name;
    if (m.plaws.size() != 4) {
      tm.outcome = {true, "the " + m.name + " fit has no P-laws to evaluate at the " + mc.name +
                              "'s pressure"};
      t.methods.push_back(std::move(tm));
      continue;
    }
    // The vehicle's law is the method's own estimate at its pressure (the report's cases use
    // it); the heavy class's the P-laws at its pressure.
    tm.car_law = fitted_vehicle_law(m);
    tm.heavy_law = law_at(m, t.heavy_pressure_Pa);
    const auto [min_Pa, max_Pa] = fitted_range_Pa(m);
    const FitExtrapolation e = fit_extrapolation(t.heavy_pressure_Pa, min_Pa, max_Pa);
    tm.outside_factor = e.factor;
    tm.extrapolated = e.beyond_paper;
    if (t.fitted_max_Pa == 0) {  // the methods fit the same loads: the first says it
      t.fitted_min_Pa = min_Pa;
      t.fitted_max_Pa = max_Pa;
      t.outside_factor = e.factor;
      t.extrapolated = e.beyond_paper;
      t.far_extrapolated = e.factor > t.far_limit;
    }
    tm.cases.assign(config.cases.size(), std::vector<report::TrafficRun>(mc.shares.size()));
    t.methods.push_back(std::move(tm));
  }

  std::vector<std::function<void()>> tasks;
  for (report::TrafficMethod& tm : t.methods) {
    if (tm.outcome.failed) continue;
    for (std::size_t i = 0; i < config.cases.size(); ++i) {
      for (std::size_t s = 0; s < mc.shares.size(); ++s) {
        tasks.push_back([&, i, s] {
          sim::Case c = config.cases[i];
          c.snapshots_s.clear();
          const double share = mc.shares[s];
          std::vector<sim::VehicleClass> traffic{
              {"vehicle", config.vehicle, c.damping_kg_s, 1.0 - share, tm.car_law}};
          if (share > 0)
            traffic.push_back({mc.name, mc.heavy, mc.damping_kg_s, share, tm.heavy_law});
          report::TrafficRun& run = tm.cases[i][s];
          run.share = share;
          try {
            const sim::CaseResult r = sim::run_traffic(traffic, config.road, solver, c,
                                                       run_control(&core::interrupt_flag()));
            run.phase = r.phase;
            run.growth_ratio = r.growth_ratio;
          } catch (const sim::SolverError& e) {
            run.outcome = {true, e.what()};
          }
        });
      }
    }
  }
  core::run_parallel(tasks, jobs);
  core::throw_if_interrupted();
}

}  // namespace washboard::app
