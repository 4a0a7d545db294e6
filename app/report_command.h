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

#include "app/config.h"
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
};

// Builds the report; returns the directory written. Throws like the other drivers.
std::string build_report(const Config& config, const ReportOptions& options);

}  // namespace washboard::app
