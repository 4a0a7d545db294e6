// `washboard report`: from consolidation data and a case list to a finished HTML report.
//
//   fit → cases → sweeps → checks → figures → HTML + summary.json
//
// The report is built in a staging directory beside the target and renamed into place only
// when complete: a failure at any stage leaves the previous report as it was. Only a new or
// empty directory, or a report this program wrote (its .washboard-report marker lists every
// file with its SHA-256, see core/replaced_directory.h), is ever replaced; anything else is refused
// first. Stages whose inputs did not change come from a cache (.washboard-cache beside the target),
// so that an unchanged nightly rebuild takes seconds.
#pragma once

#include <string>
#include <vector>

#include "config/config.h"
#include "core/file_cache.h"
#include "report/facts.h"

namespace washboard::app {

struct ReportOptions {
  std::string out_dir = "out/report";
  int jobs = 0;              // worker threads; 0: all cores
  bool quiet = false;        // no stage lines on stderr
  bool progress = false;     // sweep progress lines (default: on a terminal)
  bool single_file = false;  // index.html with the figures embedded as data URIs
  bool use_cache = true;
  std::string cache_dir;  // default: .washboard-cache beside out_dir
  std::uintmax_t cache_limit_bytes = core::kDefaultCacheLimitBytes;  // core::trim_cache
};

// What a report run did: the directory written, and the runs and checks of its own that
// failed (a case unstable under a fitted law, a fit method that did not converge): each is
// on the page and in summary.json, and any of them makes the command's status 1.
struct ReportOutcome {
  std::string out_dir;
  std::vector<std::string> failures;
};

// Builds the report. Throws like the other drivers (nothing is replaced then).
ReportOutcome build_report(const Config& config, const ReportOptions& options);

}  // namespace washboard::app
