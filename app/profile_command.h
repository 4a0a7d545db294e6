// `washboard profile`: a measured longitudinal road profile analysed without any model
// (docs/architecture.md §4.7; the result, profile.json, in §6.9).
#pragma once

#include <string>
#include <vector>

#include "profile/analysis.h"
#include "profile/profile_data.h"

namespace washboard::app {

struct ProfileCommandOptions {
  std::string data_file;
  std::string out_dir;
  profile::ProfileReadOptions read;
  profile::AnalysisOptions analysis;
};

// "MIN_M,MAX_M" as two wavelengths [m]; throws std::invalid_argument (exit 2) naming --band.
void parse_band(const std::string& text, profile::AnalysisOptions& options);

// Reads and analyses the profile, draws profile.png and psd.png, and writes them with
// profile.json into DIR, all or none. Throws profile::InputError (bad data, exit 2) before
// anything is written; core::OutputError or render::RenderError (exit 1) when writing or
// drawing fails. Returns the files written.
std::vector<std::string> run_profile_command(ProfileCommandOptions options);

}  // namespace washboard::app
