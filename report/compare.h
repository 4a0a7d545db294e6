// `washboard compare BASELINE NEW`: what changed between two reports, by how much, and
// whether it matters (the job pytest-mpl does for matplotlib figures).
//
// A report is a directory with summary.json (or the path of a summary.json, its figures
// and data beside it). Figures are compared by pixels: equal checksums are "same",
// otherwise the RMS difference on 0..255 (as matplotlib computes it), the largest channel
// difference, the differing pixels and a difference image. Numbers: each case's phase and
// G(T)/G(0), the phase maps' cells, the fits' estimates in units of their sigma. The
// configuration and versions are compared first, so that a reader sees why.
#pragma once

#include <stdexcept>
#include <string>

namespace washboard::report {

// A missing or malformed summary.json, or an --out that is not ours to replace: exit 2.
class CompareInputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct CompareOptions {
  std::string baseline;  // report directory or summary.json
  std::string candidate;
  std::string out_dir;    // DIR/index.html, DIR/compare.json, DIR/figures/
  double figure_rms = 0;  // a figure counts as changed when its RMS exceeds this
  double sigma = 1;       // a fit estimate when |new - baseline| exceeds this many sigma
  double growth_rel = 0;  // a case's G(T)/G(0) when |new/baseline - 1| exceeds this
};

struct CompareResult {
  int status = 0;          // 0 nothing exceeds its threshold, 1 something does, 2 bad input
  std::string summary;     // one line for stdout
  std::string bad_input;   // one line for stderr when status is 2 (the figures that failed)
  std::string index_html;  // path written
};

// Throws CompareInputError (bad input, nothing written) or OutputError (cannot write).
CompareResult run_compare(const CompareOptions& options);

}  // namespace washboard::report
