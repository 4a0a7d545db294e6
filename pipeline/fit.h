// The fit stage: the report's, and what `washboard fit` (app/fit_command.h) writes.
#pragma once

#include <string>

#include "config/config.h"
#include "fit/fit.h"

namespace washboard::app {

// The consolidation data to fit, as bytes: `data_file` (read once, with the CSV size
// limit), or the built-in synthetic data set when it is empty. Throws fit::InputError.
std::string consolidation_text(const std::string& data_file);
// Those bytes parsed, named `data_file` or kBuiltinDataName in messages.
fit::Dataset parse_consolidation_data(const std::string& text, const std::string& data_file);

// The fit stage on parsed data.
fit::FitReport compute_fit(const Config& config, const fit::Dataset& data);

// The fit stage on `data_file` (empty: the built-in data) with the configuration's [fit]
// options, the vehicle pressure M g / S of [vehicle], and, when the data say they are
// synthetic with the seed of [fit].synth_recipe, that recipe as the truth (Monte-Carlo
// re-fit, truth columns).
fit::FitReport compute_fit(const Config& config, const std::string& data_file);

}  // namespace washboard::app
