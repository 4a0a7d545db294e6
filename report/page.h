// The report's files from its facts: figures (PNG), index.html (Mustache), summary.json and
// data/*. Everything written is a function of the facts, so that the same facts give the
// same files (but for the build date and the stage times).
#pragma once

#include <functional>
#include <string>

#include "report/facts.h"

namespace washboard::report {

struct PageOptions {
  bool single_file = false;  // index.html with the figures as data URIs
  int jobs = 0;              // threads drawing figures; 0: all cores
};

// Writes every file of the report into `dir` (the staging directory); adds the "total"
// stage time, `elapsed_s`, to d.timings.
void write_report_files(Facts& d, const PageOptions& options, const std::string& dir,
                        double elapsed_s);

// The note under the vehicle table: what its columns are, naming the synthetic truth and the
// Monte-Carlo spread only where the facts have them.
std::string vehicle_table_note(const Facts& d);

}  // namespace washboard::report
