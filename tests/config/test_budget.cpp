// The run budget (config/budget.h), called directly: every limit passes a run at exactly its
// estimate and refuses it just above, with the estimate, the limit and what to change in
// one message; the estimates are the run's own plan (sim/run_plan.h); the Courant and
// model-domain refusals say why. Through the binary: tests/app/test_faults.cpp [budget].
#include "catch.h"

#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "config/budget.h"
#include "config/config.h"
#include "sim/cost.h"
#include "sim/grid.h"
#include "sim/run_plan.h"
#include "sim/stability.h"

namespace wa = washboard::app;
namespace ws = washboard::sim;

namespace {

// The ConfigError's message, or "" when none was thrown.
std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const wa::ConfigError& e) {
    return e.what();
  }
  return "";
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Just below v: a limit the estimate v breaks.
double below(double v) {
  return v * (1 - 1e-9);
}

}  // namespace

TEST_CASE("budget: each limit passes at the estimate and refuses just above, saying which",
          "[budget]") {
  const wa::Config c = wa::load_config("", {});
  const ws::Case& fig9 = *c.find_case("fig9");
  const ws::RunPlan plan = ws::plan_run(c.vehicle, c.road, c.solver, fig9, true);
  REQUIRE(plan.steps_known);
  REQUIRE(plan.cells == 104);  // the resonance grid on 1 m
  const std::string what = "case \"fig9\" (maccormack) would take an estimated ";

  struct Limit {
    double wa::BudgetLimits::*field;
    double estimate;
    std::string says;  // of the estimate and the limit
  };
  const std::vector<Limit> limits = {
      {&wa::BudgetLimits::max_cells, static_cast<double>(plan.cells),
       "104 grid cells x 7.49e+06 steps and "},
      {&wa::BudgetLimits::max_outputs, static_cast<double>(c.solver.outputs),
       "60 output samples (limit 59): refused before starting; lower solver.outputs"},
      {&wa::BudgetLimits::max_steps, plan.steps,
       "7.49e+06 steps (7.79e+08 cell updates) (limit 7.49e+06 steps): refused before "
       "starting; lower solver.duration_s or solver.cells, raise solver.courant (up to "},
      {&wa::BudgetLimits::max_cell_updates, plan.cell_updates,
       "7.79e+08 cell updates (7.49e+06 steps) (limit 7.79e+08 cell updates): refused before "
       "starting; lower solver.duration_s or solver.cells"},
      {&wa::BudgetLimits::max_duration_s, c.solver.duration_s,
       "3.6e+03 s of road time (limit 3.6e+03 s): refused before starting; lower "
       "solver.duration_s"},
      {&wa::BudgetLimits::max_memory_bytes, plan.memory_bytes, " of memory (limit "},
  };
  for (const Limit& l : limits) {
    INFO(l.says);
    wa::BudgetLimits at;
    at.*l.field = l.estimate;
    CHECK(refusal([&] { wa::check_sim_budget(c, {"fig9"}, at); }).empty());
    wa::BudgetLimits under;
    under.*l.field = l.field == &wa::BudgetLimits::max_outputs ? l.estimate - 1 : below(l.estimate);
    const std::string e = refusal([&] { wa::check_sim_budget(c, {"fig9"}, under); });
    CHECK(e.rfind(what, 0) == 0);
    CHECK(has(e, l.says));
    CHECK(has(e, "refused before starting; "));
  }
  // The grid first: a count of steps on an absurd grid means nothing.
  wa::BudgetLimits both;
  both.max_cells = 1;
  both.max_steps = 1;
  CHECK(has(refusal([&] { wa::check_sim_budget(c, {"fig9"}, both); }), "(limit 1 cells)"));
}

TEST_CASE("budget: the step hint offers a Courant number only up to the stability limit",
          "[budget]") {
  wa::Config c = wa::load_config("", {});
  const ws::Case& fig9 = *c.find_case("fig9");
  const double limit = ws::maccormack_courant_limit(c.vehicle, 104, 1.0, fig9.damping_kg_s);
  REQUIRE(limit > 0.89);
  REQUIRE(limit < 0.9);
  wa::BudgetLimits few;
  few.max_steps = 1e3;
  const std::string raise = "raise solver.courant (up to " +
                            std::to_string(std::floor(limit * 1000) / 1000).substr(0, 5) +
                            ", its stability limit here)";
  CHECK(has(refusal([&] { wa::check_sim_budget(c, {"fig9"}, few); }), raise));
  // Within 5 % of the limit already: no raise worth offering.
  c.solver.courant = 0.96 * limit;
  const std::string near = refusal([&] { wa::check_sim_budget(c, {"fig9"}, few); });
  CHECK(has(near,
            " cell updates) (limit 1e+03 steps): refused before starting; lower "
            "solver.duration_s or solver.cells, or use solver.method = \"quasi-static\""));
  CHECK_FALSE(has(near, "raise solver.courant"));
}

TEST_CASE("budget: the CPU times returned are the plans' cell updates, for the cases asked",
          "[budget]") {
  wa::Config c = wa::load_config("", {});
  REQUIRE(c.cases.size() == 2);
  const std::map<std::string, double> all = wa::check_sim_budget(c, {});
  REQUIRE(all.size() == 2);
  for (const ws::Case& k : c.cases) {
    INFO(k.name);
    const ws::RunPlan plan = ws::plan_run(c.vehicle, c.road, c.solver, k);
    REQUIRE(all.count(k.name) == 1);
    CHECK(all.at(k.name) == plan.cell_updates * wa::kCellUpdate_s);
    CHECK(wa::cpu_seconds(plan) == plan.cell_updates * wa::kCellUpdate_s);
    CHECK(all.at(k.name) > 1);  // 7.8e8 updates: seconds, not nothing
    CHECK(all.at(k.name) < 60);
  }
  CHECK(wa::check_sim_budget(c, {"fig10"}).size() == 1);
  // A name the configuration does not have is the caller's to refuse: nothing checked.
  wa::BudgetLimits none;
  none.max_cells = 0;
  CHECK(wa::check_sim_budget(c, {"no-such-case"}, none).empty());
  // The characteristics' update costs two of MacCormack's.
  c.solver.method = ws::Method::kCharacteristics;
  const ws::RunPlan chars = ws::plan_run(c.vehicle, c.road, c.solver, c.cases.front());
  CHECK(chars.cost_per_cell_update == ws::kCharacteristicsCellCost);
  CHECK(wa::check_sim_budget(c, {c.cases.front().name}).begin()->second ==
        chars.cell_updates * 2 * wa::kCellUpdate_s);
  // The quasi-static solver's steps are not known in advance: no time, but its size checked.
  c.solver.method = ws::Method::kQuasiStatic;
  CHECK(wa::check_sim_budget(c, {}).empty());
  CHECK(has(refusal([&] { wa::check_sim_budget(c, {}, none); }), "(quasi-static) would take "));
}

TEST_CASE("budget: above the stability limit maccormack is refused, undamped at any Courant",
          "[budget]") {
  wa::Config c = wa::load_config("", {"solver.grid=\"per-wavelength\""});
  const double limit = ws::maccormack_courant_limit(c.vehicle, 64, 1.0, 2e4);
  c.solver.courant = limit;
  CHECK(refusal([&] { wa::check_sim_budget(c, {"fig9"}); }).empty());
  c.solver.courant = 0.845;
  CHECK(refusal([&] { wa::check_sim_budget(c, {"fig9"}); }) ==
        "case \"fig9\" (maccormack): solver.courant = 0.845 is above the scheme's stability "
        "limit 0.842 here (von Neumann analysis of the grid; above it the run blows up); lower "
        "solver.courant");
  // The other methods have no Courant limit of MacCormack's.
  c.solver.method = ws::Method::kQuasiStatic;
  CHECK(refusal([&] { wa::check_sim_budget(c, {"fig9"}); }).empty());
  c.solver.method = ws::Method::kMacCormack;
  c.solver.courant = 0.5;
  c.cases.front().damping_kg_s = 0;
  CHECK(has(refusal([&] { wa::check_sim_budget(c, {c.cases.front().name}); }),
            ": maccormack is unstable at every solver.courant without damping (damping_kg_s = "
            "0"));
}

TEST_CASE("budget: durations read in seconds, minutes or hours", "[budget]") {
  CHECK(wa::duration_text(0) == "about 0 s");
  CHECK(wa::duration_text(55) == "about 55 s");
  CHECK(wa::duration_text(89.4) == "about 89 s");
  CHECK(wa::duration_text(90) == "about 1.5 min");
  CHECK(wa::duration_text(5399) == "about 90 min");
  CHECK(wa::duration_text(5400) == "about 1.5 h");
  CHECK(wa::duration_text(8280) == "about 2.3 h");
  CHECK(wa::duration_text(HUGE_VAL) == "without end");
  CHECK(wa::duration_text(std::numeric_limits<double>::quiet_NaN()) == "without end");
}

TEST_CASE("budget: a solver's own limits are the budget's, with the stop request", "[budget]") {
  std::atomic<bool> stop{false};
  wa::BudgetLimits l;
  l.max_steps = 11;
  l.max_cell_updates = 22;
  l.max_cell_evaluations = 33;
  const ws::RunControl r = wa::run_control(&stop, l);
  CHECK(r.stop == &stop);
  CHECK(r.max_steps == 11);
  CHECK(r.max_cell_updates == 22);
  CHECK(r.max_cell_evaluations == 33);
  const ws::RunControl d = wa::run_control(nullptr);
  CHECK(d.stop == nullptr);
  CHECK(d.max_steps == wa::BudgetLimits{}.max_steps);
}

TEST_CASE("budget: a sweep is held to its grid size, its slowest point and its sum", "[budget]") {
  wa::Config c = wa::load_config("", {});
  c.sweep.method = ws::Method::kMacCormack;
  c.sweep.axes = {{"wavelength_m", {0.5, 1.0, 2.0}, {}}, {"damping_kg_s", {2e4, 1e5}, {}}};
  // The sum over the grid: each wavelength's plan, times the two dampings.
  ws::SolverOptions solver = c.solver;
  solver.method = ws::Method::kMacCormack;
  double updates = 0;
  for (double wavelength_m : c.sweep.axes[0].values) {
    ws::Case k;
    k.wavelength_m = wavelength_m;
    updates += 2 * ws::plan_run(c.vehicle, c.road, solver, k).cell_updates;
  }
  wa::BudgetLimits l;
  l.max_sweep_cell_updates = updates;
  CHECK(refusal([&] { wa::check_sweep_budget(c, l); }).empty());
  l.max_sweep_cell_updates = below(updates);
  const std::string sum = refusal([&] { wa::check_sweep_budget(c, l); });
  CHECK(sum.rfind("the sweep (maccormack) would take an estimated ", 0) == 0);
  CHECK(has(sum, " cell updates over 6 grid points (limit "));
  CHECK(has(sum, "or use sweep.method = \"quasi-static\""));

  l = {};
  l.max_sweep_cells = 6;
  CHECK(refusal([&] { wa::check_sweep_budget(c, l); }).empty());
  l.max_sweep_cells = 5;
  CHECK(refusal([&] { wa::check_sweep_budget(c, l); }) ==
        "the sweep (maccormack) would take an estimated 6 grid points (limit 5 grid points): "
        "refused before starting; lower the sweep counts");
  // A single point over a run's limit: the slowest, the longest wavelength's.
  ws::Case longest;
  longest.wavelength_m = 2.0;
  l = {};
  l.max_cell_updates = below(ws::plan_run(c.vehicle, c.road, solver, longest).cell_updates);
  CHECK(refusal([&] {
          wa::check_sweep_budget(c, l);
        }).rfind("the sweep (maccormack) at its slowest point would take an estimated ", 0) == 0);
  // A wavelength the road's length does not hold a whole number of.
  c.road.length_m = 2.0;
  c.sweep.axes[0].values = {0.5, 1.0, 0.75};
  CHECK(refusal([&] { wa::check_sweep_budget(c); }) ==
        ws::road_length_refusal(2.0, "the swept", 0.75));
  // No axes, no sweep: nothing to hold, whatever the limits.
  c.sweep.axes.clear();
  l.max_sweep_cells = 0;
  CHECK(refusal([&] { wa::check_sweep_budget(c, l); }).empty());
}

TEST_CASE("budget: the report's maccormack checks of a quasi-static map are summed", "[budget]") {
  wa::Config c = wa::load_config("", {});
  const std::vector<ws::Case> cells = {{"a", 1.0, 2e4, {}}, {"b", 2.0, 1e5, {}}};
  ws::SolverOptions solver = c.solver;
  solver.method = ws::Method::kMacCormack;
  double updates = 0;
  for (const ws::Case& k : cells)
    updates += ws::plan_run(c.vehicle, c.road, solver, k).cell_updates;
  c.sweep.method = ws::Method::kQuasiStatic;
  wa::BudgetLimits l;
  l.max_check_cell_updates = 2 * updates;
  CHECK(wa::check_solver_checks_budget(c, cells, 2, l) == 2 * updates);
  l.max_check_cell_updates = below(2 * updates);
  const std::string e = refusal([&] { wa::check_solver_checks_budget(c, cells, 2, l); });
  CHECK(e.rfind("the report's maccormack checks of its phase maps would take an estimated ", 0) ==
        0);
  CHECK(has(e, " cell updates over 4 cells (limit "));
  // A maccormack map's check is quasi-static: not this budget's.
  c.sweep.method = ws::Method::kMacCormack;
  l.max_check_cell_updates = 0;
  CHECK(wa::check_solver_checks_budget(c, cells, 2, l) == 0);
}

TEST_CASE("budget: the road at t = 0 is held to the model's domain and the quasi-static budget",
          "[budget]") {
  ws::QuasiStaticStart start;
  start.cells = 64;
  start.time_unit_s = 0.01;
  start.height_unit_m = 9.81e-4;  // g / omega0^2 at 100 rad/s
  start.max_height_m = 1e-3;
  start.rms_m = 7e-4;
  start.settlement_rate_m_s = 1e-4;
  start.stiffness_per_s = 1e-3;
  ws::Road sine, random;
  random.initial = ws::RoadInitial::kRandom;
  ws::SolverOptions maccormack, quasi;
  quasi.method = ws::Method::kQuasiStatic;

  // Roughness: what double precision carries through the contact force, 2.2e-10 g / omega0^2.
  const double floor_m = wa::kMinRoughness_height_units * start.height_unit_m;
  ws::QuasiStaticStart flat = start;
  flat.rms_m = 0;
  CHECK(wa::check_road_start("x", flat, sine, maccormack, 0, 1) == 0);  // a flat sine may be
  CHECK(refusal([&] {
          wa::check_road_start("x", flat, random, maccormack, 0, 1);
        }).rfind("x: the road's initial rms height 0 m is below 2.16e-13 m", 0) == 0);
  flat.rms_m = floor_m;
  CHECK(refusal([&] { wa::check_road_start("x", flat, random, maccormack, 0, 1); }).empty());
  flat.rms_m = below(floor_m);
  CHECK_FALSE(refusal([&] { wa::check_road_start("x", flat, sine, maccormack, 0, 1); }).empty());

  // Settlement: up to one static deflection per response time; a sine is not held to it.
  ws::QuasiStaticStart fast = start;
  fast.settlement_rate_m_s = start.height_unit_m / start.time_unit_s;
  CHECK(refusal([&] { wa::check_road_start("x", fast, random, maccormack, 0, 1); }).empty());
  fast.settlement_rate_m_s *= 1.01;
  const std::string rough =
      refusal([&] { wa::check_road_start("x", fast, random, maccormack, 0, 1); });
  CHECK(rough.rfind("x: the road is too rough for the model: at its heights (up to 1 mm", 0) == 0);
  CHECK(has(rough, " 1.01 static deflections g / omega0^2 per response time 1 / omega0"));
  CHECK(refusal([&] { wa::check_road_start("x", fast, sine, maccormack, 0, 1); }).empty());

  // The quasi-static solver's work: its estimate's CPU time returned, refused above either
  // limit (the time first).
  const ws::QuasiStaticWork w = ws::quasi_static_work(start, quasi, 3, 1);
  REQUIRE(w.cell_evaluations > 0);
  CHECK(wa::check_road_start("x", start, sine, quasi, 3, 1) == w.fft_work * wa::kFftWork_s);
  CHECK(wa::cpu_seconds(w) == w.fft_work * wa::kFftWork_s);
  wa::BudgetLimits l;
  l.max_cell_evaluations = w.cell_evaluations;
  l.max_quasi_static_cpu_s = wa::cpu_seconds(w);
  CHECK(refusal([&] { wa::check_road_start("x", start, sine, quasi, 3, 1, l); }).empty());
  l.max_cell_evaluations = below(w.cell_evaluations);
  const std::string evaluations =
      refusal([&] { wa::check_road_start("x", start, sine, quasi, 3, 1, l); });
  CHECK(evaluations.rfind("x would take an estimated ", 0) == 0);
  CHECK(has(evaluations, " cell evaluations of dH/dt on 64 cells, about "));
  CHECK(has(evaluations, " cell evaluations): refused before starting; lower solver.duration_s"));
  CHECK_FALSE(has(evaluations, "stiffest cell"));
  l.max_quasi_static_cpu_s = below(wa::cpu_seconds(w));
  CHECK(has(refusal([&] { wa::check_road_start("x", start, sine, quasi, 3, 1, l); }),
            " s of CPU): refused before starting"));
  // A stiff road, no integrator to take over: the message says what holds the step down.
  ws::QuasiStaticStart stiff = start;
  stiff.stiffness_per_s = 1e6;
  REQUIRE(ws::quasi_static_work(stiff, quasi, 3, 1).stiffness_bound);
  CHECK(has(refusal([&] { wa::check_road_start("x", stiff, sine, quasi, 3, 1); }),
            "; its stiffest cell relaxes at 1e+06 /s, which holds Dormand-Prince's step below "
            "3.3e-06 s on 64 cells"));
}
