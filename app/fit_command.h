// `washboard fit`: the fit stage (pipeline/fit.h) written as fit.json.
#pragma once

#include <string>

#include "config/config.h"

namespace washboard::app {

// `washboard fit`: writes DIR/fit.json (whole, or not at all).
std::string run_fit_command(const Config& config, const std::string& data_file,
                            const std::string& out_dir);

}  // namespace washboard::app
