// The report's files from its computed data: figures (PNG), index.html (Mustache),
// summary.json and data/*. Everything here is a function of ReportData, so that the same
// data give the same files (but for the build date and the stage times).
#pragma once

#include <string>

#include "app/report_command.h"
#include "core/atomic_file.h"
#include "core/interrupt.h"

namespace washboard::report {

// Until the report reads plain facts: its data are still the orchestration's.
using namespace washboard::app;
using namespace washboard::core;

// Writes every file of the report into `dir` (the staging directory).
void write_report_files(ReportData& data, const ReportOptions& options, const std::string& dir,
                        double elapsed_s);

// Numbers as the tables print them (4 significant digits), so tests can compare a table
// cell with the value in fit.json.
std::string table_number(double value);

}  // namespace washboard::report
