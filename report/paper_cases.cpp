#include "report/paper_cases.h"

namespace washboard::report {

const std::vector<PaperCase>& paper_cases() {
  static const std::vector<PaperCase> cases = {{"fig9", 1.0, 2.0e4, sim::Phase::kCorrugated},
                                               {"fig10", 1.0, 1.0e5, sim::Phase::kFlattened}};
  return cases;
}

}  // namespace washboard::report
