// The fit stage: the report's, and what `washboard fit` (app/fit_command.h) writes.
#pragma once

#include <string>

#include "config/config.h"
#include "core/file_cache.h"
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

// The report's fit stage: compute_fit on `text` (the bytes consolidation_text read from
// `data_file`), or its result from `cache` when every input is the same (docs/architecture.md
// §6.7), bit for bit the fit it would compute: the key is "fit 1|", fit_code_identity()
// (pipeline/code_identity.h), the SHA-256 of `text`, the data's name, every FitOptions field
// that changes the result, the vehicle pressure, and the synthetic recipe taken as the truth
// (or none). A damaged entry is computed again and replaced. `from_cache` (nullable) says
// which. Throws what compute_fit throws.
fit::FitReport cached_fit(const Config& config, const std::string& text,
                          const std::string& data_file, const core::FileCache& cache,
                          bool* from_cache = nullptr);
// The same with the entry keyed by `code_identity` instead: one cached under another identity
// is never served.
fit::FitReport cached_fit(const Config& config, const std::string& text,
                          const std::string& data_file, const core::FileCache& cache,
                          const std::string& code_identity, bool* from_cache = nullptr);

}  // namespace washboard::app
