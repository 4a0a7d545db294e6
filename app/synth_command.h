// `washboard synth`: a synthetic consolidation data set from a recipe.
#pragma once

#include <string>

namespace washboard::app {

// `washboard synth`: the recipe's data set, written to `out_csv` ("-": standard output;
// the recipe file itself is refused).
void run_synth_command(const std::string& recipe_file, const std::string& out_csv);

}  // namespace washboard::app
