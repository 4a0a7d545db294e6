// sim::RunControl: a stop request ends every solver, and a run's work stays within its
// budget (refused before the first step where the steps are known, stopped with the time
// reached and the cause where they are not).
#include <catch2/catch.hpp>

#include <atomic>
#include <string>

#include "sim/solver.h"

namespace ws = washboard::sim;

namespace {

ws::CaseResult run(const ws::SolverOptions& options, const ws::RunControl& control,
                   const ws::SoftnessLaw& law = {}) {
  return ws::run_case({}, {}, law, options, {"rc", 1.0, 2e4, {}}, control);
}

}  // namespace

TEST_CASE("run control: a set stop flag ends every solver with Interrupted", "[sim][control]") {
  const auto method =
      GENERATE(ws::Method::kMacCormack, ws::Method::kHeunCentral, ws::Method::kQuasiStatic);
  ws::SolverOptions options;
  options.method = method;
  options.duration_s = 60;
  const std::atomic<bool> stop{true};
  ws::RunControl control;
  control.stop = &stop;
  try {
    run(options, control);
    FAIL("the run ignored its stop flag");
  } catch (const ws::Interrupted& e) {
    CHECK(std::string(e.what()).find(ws::to_string(method)) != std::string::npos);
  }
  // Unset, the same run finishes (heun-central by blowing up, as it always does).
  const std::atomic<bool> go{false};
  control.stop = &go;
  if (method == ws::Method::kHeunCentral) {
    CHECK_THROWS_AS(run(options, control), ws::SolverError);
  } else {
    CHECK(run(options, control).t_s.back() == 60.0);
  }
}

TEST_CASE("run control: an explicit run beyond its budget is refused before its first step",
          "[sim][control]") {
  const auto method = GENERATE(ws::Method::kMacCormack, ws::Method::kHeunCentral);
  ws::SolverOptions options;
  options.method = method;
  options.duration_s = 3600;  // 4.6e6 steps
  ws::RunControl control;
  control.max_steps = 1e6;
  try {
    run(options, control);
    FAIL("the run was not refused");
  } catch (const ws::SolverError& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find("would take 4.61e+06 steps") != std::string::npos);
    CHECK(what.find("refused before starting") != std::string::npos);
  }
  control.max_steps = 0;
  control.max_cell_updates = 1e8;  // 2.9e8 needed
  CHECK_THROWS_AS(run(options, control), ws::SolverError);
}

TEST_CASE("run control: a quasi-static run stops when its budget is used up", "[sim][control]") {
  ws::SolverOptions options;
  options.method = ws::Method::kQuasiStatic;
  const ws::CaseResult free = run(options, {});
  ws::RunControl control;
  // Half the attempts the run needs (six evaluations of 64 cells each).
  control.max_cell_evaluations = 0.5 * free.stats.steps * 6 * 64;
  try {
    run(options, control);
    FAIL("the run ignored its budget");
  } catch (const ws::SolverError& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find("quasi-static run stopped at t = ") == 0);
    CHECK(what.find("budget") != std::string::npos);
    CHECK(what.find("step size") != std::string::npos);
  }
  control.max_cell_evaluations = 2 * free.stats.steps * 6 * 64;
  CHECK(run(options, control).amplitude_m == free.amplitude_m);  // a budget changes no result
}
