// The report's files from its computed data: figures (PNG), index.html (Mustache),
// summary.json and data/*. Everything here is a function of ReportData, so that the same
// data give the same files (but for the build date and the stage times).
#pragma once

#include <string>

#include "report/report.h"

namespace washboard::report {

struct ReportOptions;

// Writes every file of the report into `dir` (the staging directory).
void write_report_files(ReportData& data, const ReportOptions& options, const std::string& dir,
                        double elapsed_s);

// Numbers as the tables print them (4 significant digits), so tests can compare a table
// cell with the value in fit.json.
std::string table_number(double value);

}  // namespace washboard::report
