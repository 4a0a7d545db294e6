// Private to config/: the sections' readers and checks, each defined in the file of its
// section (vehicle_road.cpp, cases_sweep.cpp, report_tables.cpp, overrides.cpp) and run in
// order by load_config (config.cpp).
#pragma once

#include <string>
#include <vector>

#include <toml++/toml.h>

#include "config/config.h"
#include "config/detail/table_reader.h"

namespace washboard::app::detail {

// vehicle_road.cpp: [vehicle] / [[vehicle]], [road], [softness], [solver] and their checks
// against each other.
void read_vehicle(const toml::table& root, Config& c);
// A node the user wrote (a file or --set), not one of the built-in defaults.
bool user_set(const toml::node* node);
void read_road(const toml::table& root, Config& c);
void check_traffic_against_softness(const toml::table& root, const Config& c);
void check_contact_against_solver(const toml::table& root, const Config& c);
void check_traffic_against_solver(const toml::table& root, const Config& c);
void read_softness(const toml::table& root, Config& c);
void read_solver(const toml::table& root, Config& c);

// cases_sweep.cpp: [[case]], [sweep], and the road checked against the cases.
void check_road_against_cases(const toml::table& root, Config& c);
bool valid_case_name(const std::string& name);
void read_cases(const toml::table& root, Config& c);
void read_sweep(const toml::table& root, Config& c);

// report_tables.cpp: the tables of the report's stages.
void read_fit(const toml::table& root, Config& c);
void read_uncertainty(const toml::table& root, Config& c);
void read_mixed_traffic(const toml::table& root, Config& c);
// A positive number no larger than `limit`, or the fallback when absent.
double positive_at_most(TableReader& r, const toml::table& t, const std::string& key,
                        double fallback, double limit);
void read_traffic_clock(const toml::table& root, Config& c);
void derive_volume_shares(const toml::table& root, Config& c);
void read_wavelength_selection(const toml::table& root, Config& c);
void read_profiles(const toml::table& root, Config& c);
void read_render(const toml::table& root, Config& c);
void read_phase(const toml::table& root, Config& c);
std::vector<double> increasing_positive(TableReader& r, const toml::table& t,
                                        const std::string& key,
                                        const std::vector<double>& fallback);
void read_stripes(const toml::table& root, Config& c);
void read_sensitivity(const toml::table& root, Config& c);
void read_onset(const toml::table& root, Config& c);
void read_contact(const toml::table& root, Config& c);

// overrides.cpp: --set KEY=VALUE.
void apply_override(toml::table& root, const std::string& assignment);

// config.cpp: toml++'s refusals in the user's words.
std::string toml_error_text(const toml::parse_error& e);
bool out_of_range(const toml::parse_error& e);

}  // namespace washboard::app::detail
