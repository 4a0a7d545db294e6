// The application's policy over the softness law (law/softness_law.h): which law a run takes,
// as the configuration's [softness] table says where it comes from, for one vehicle and for
// each class of mixed traffic; and what is said when a fitted law is extrapolated.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/config.h"
#include "fit/fit.h"
#include "law/softness_law.h"
#include "sim/parameters.h"

namespace washboard::app {

// softness.fit_file's JSON (ConfigError when it cannot be read or parsed).
nlohmann::json read_fit_json(const std::string& path);

// Table 1, custom lines, or a method's vehicle law read from a fit.json (ConfigError when
// that file cannot be read or holds no such law).
law::SoftnessLaw vehicle_softness(const Config& config);

using sim::contact_pressure_Pa;

// How far a pressure lies outside a fit's range (law::PressureRange::outside_factor), and
// whether that is an extrapolation beyond the paper's own (paper_extrapolation_factor()).
struct FitExtrapolation {
  double factor = 1;
  bool beyond_paper = false;
};
FitExtrapolation fit_extrapolation(const law::PressureRange& fitted, double pressure_Pa);

// A fitted law evaluated more than this many times outside the fitted loads' pressures (a
// decade: the P-laws are straight lines in log P through the loads, with no data there) is
// said on stderr and in the report, not only in the JSON; the run goes on (its numbers are
// what that law gives), as the paper's own 2.76 does silently.
inline constexpr double kFarExtrapolation = 10;

// Classes whose fitted law lies `factor` times outside the fitted loads, as one warning
// line each (without "washboard: warning: "): `names` are quoted class names ("\"van\"").
// `up_to`: the largest factor of several (a sweep's cells give the class other pressures).
std::string far_extrapolation_warning(const std::string& names, double factor, bool up_to);

// The lines far_extrapolation_warning gives for classes beyond kFarExtrapolation, `factors`
// in class order, name and factor each; consecutive classes of one factor share a line, and
// a name repeated there (the nodes of a speed distribution, named by their class) is said once.
std::vector<std::string> far_extrapolation_warnings(
    const std::vector<std::pair<std::string, double>>& factors, bool up_to);

// The softness law of one class of mixed traffic (docs/model.md §2.9), at its own pressure
// P = M g / S: Table 1 holds at the paper's vehicle pressure only (load_config refuses a
// class at another); a custom law is taken as it is for every class; a fit's law is taken at
// P (law::PressureLaws::at), with how far P lies outside the fitted loads.
struct ClassSoftness {
  law::SoftnessLaw law;
  double pressure_Pa = 0;
  bool from_fit = false;
  double outside_factor = 1;  // from_fit only
  bool extrapolated = false;
};
std::vector<ClassSoftness> traffic_softness(const Config& config);

// The same for any vehicle, with the fit's P-laws read once: for a sweep, whose cells give a
// class other masses and contact areas (sim::SweepInputs::class_law).
class ClassSoftnessLaws {
 public:
  explicit ClassSoftnessLaws(const Config& config);  // ConfigError: the fit cannot be read
  ClassSoftness at(const sim::Vehicle& vehicle) const;

 private:
  SoftnessSource source_;
  law::SoftnessLaw custom_;
  std::optional<law::PressureLaws> laws_;
};

// The paper's extrapolation: its vehicle pressure P_v (1000 kg on 0.16 m^2) over its heaviest
// load's, 6.4 kg on the 6 cm specimen, 61292 / 22198 = 2.761.
double paper_extrapolation_factor();

// The classes a case runs under: the configuration's traffic with each class's law, and
// the case's damping where a class has none of its own.
std::vector<sim::VehicleClass> case_traffic(const Config& config,
                                            const std::vector<ClassSoftness>& softness,
                                            const sim::Case& c);

}  // namespace washboard::app
