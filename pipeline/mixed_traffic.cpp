#include "pipeline/mixed_traffic.h"

#include <functional>
#include <string>
#include <utility>

#include "config/budget.h"
#include "config/softness.h"
#include "core/interrupt.h"
#include "core/task_pool.h"
#include "sim/solver.h"

namespace washboard::app {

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
    // Each class's law is the method's at its pressure: the vehicle's is the fit's own
    // estimate (the fit's vehicle pressure is the vehicle's, as the report's cases run it).
    const law::PressureLaws laws = fit::pressure_laws(m);
    tm.car_law = laws.at(t.car_pressure_Pa);
    tm.heavy_law = laws.at(t.heavy_pressure_Pa);
    const FitExtrapolation e = fit_extrapolation(laws.fitted, t.heavy_pressure_Pa);
    tm.outside_factor = e.factor;
    tm.extrapolated = e.beyond_paper;
    if (t.fitted.empty()) {  // the methods fit the same loads: the first says it
      t.fitted = laws.fitted;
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
