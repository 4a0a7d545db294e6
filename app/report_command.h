// `washboard report`: from consolidation data and a case list to a finished HTML report.
//
//   fit → cases → sweeps → checks → figures → HTML + summary.json
//
// The report is built in a staging directory beside the target and renamed into place only
// when complete: a failure at any stage leaves the previous report as it was. Only a new or
// empty directory, or a report this program wrote (its .washboard-report marker lists every
// file, see app/report_target.h), is ever replaced; anything else is refused first. Stages whose
// inputs did not change come from a cache (.washboard-cache beside the target), so that an
// unchanged nightly rebuild takes seconds.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "app/config.h"
#include "app/sweep_command.h"
#include "fit/fit.h"
#include "report/provenance.h"
#include "sim/solver.h"

namespace washboard::app {

struct ReportOptions {
  std::string out_dir = "out/report";
  int jobs = 0;              // worker threads; 0: all cores
  bool quiet = false;        // no stage lines on stderr
  bool progress = false;     // sweep progress lines (default: on a terminal)
  bool single_file = false;  // index.html with the figures embedded as data URIs
  bool use_cache = true;
  std::string cache_dir;  // default: .washboard-cache beside out_dir
};

// How one of the report's own runs or checks ended. Only what the configuration asks for
// (its cases with its solver and law; the fit method its softness law comes from) sinks
// the report; any other run or check that fails is recorded, with its message, on the
// page and in summary.json ("status": "ok" or "failed", "message").
struct Outcome {
  bool failed = false;
  std::string message;  // why it failed; empty when it did not
  const char* status() const { return failed ? "failed" : "ok"; }
};

// One road-model run the report shows.
struct CaseRun {
  std::string name;  // the case's name
  std::string law;   // which softness law: "Table 1", "custom", "fit: paper", ...
  sim::SoftnessLaw softness;
  sim::SolverOptions solver;
  sim::Case c;
  sim::CaseResult result;
  bool from_cache = false;
  Outcome outcome;  // a failed run has no result
};

// Linear theory (docs/model.md §2.6): measured against analytic growth rates, per (lambda, b).
struct LinearCheck {
  double wavelength_m = 0, damping_kg_s = 0, wavenumber = 0;
  double analytic_per_s = 0, maccormack_per_s = 0, quasi_static_per_s = 0;
  Outcome outcome;  // failed: a run failed, its measured rate is NaN
};

// The appendix scheme run on the first case: it must blow up, and when it did.
struct HeunCheck {
  bool blew_up = false;
  std::string message;
  double duration_s = 0;  // how long it was asked to run
  Outcome outcome;        // failed: it could not be run (blowing up is its expected end)
};

// Everything the report computed, before it is drawn.
struct ReportData {
  Config config;
  report::Provenance provenance;
  std::string data_file;    // empty: the built-in synthetic data (kBuiltinDataName)
  std::string data_sha256;  // of the bytes fitted
  fit::FitReport fit;
  std::string fit_json;
  std::vector<CaseRun> cases;         // [[case]] with the configured solver and law
  std::vector<CaseRun> cases_quasi;   // the same with quasi-static (agreement)
  std::vector<CaseRun> cases_fitted;  // the same with each fit method's vehicle law
  SweepOutcome sweep_height, sweep_settlement;
  std::vector<LinearCheck> linear;
  HeunCheck heun;
  std::vector<std::pair<std::string, double>> timings;  // stage → seconds
};

// Builds the report; returns the directory written. Throws like the other drivers.
std::string build_report(const Config& config, const ReportOptions& options);

}  // namespace washboard::app
