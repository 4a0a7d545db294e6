// The parameters a sweep may vary: one list, which the sweep sets and the configuration
// validates [sweep] against. Plain data: no solver behind it.
#pragma once

#include <string>
#include <vector>

#include "sim/parameters.h"

namespace washboard::sim {

// A numeric key of [vehicle], [road], [[case]] or a [[vehicle]] class that a sweep may vary.
struct SweepParameter {
  const char* name;
  bool positive;  // its values must be > 0 (else >= 0)
  // Where a value goes: into the vehicle, road or case, or into a class of mixed traffic
  // (SweepAxis::vehicle_class). nullptr where the parameter has no such place (a share
  // belongs to a class only; a wavelength to the case only).
  double* (*field)(Vehicle&, Road&, Case&);
  double* (*class_field)(VehicleClass&);
};

// Every parameter a sweep may vary, in the order the configuration lists [sweep]'s keys.
const std::vector<SweepParameter>& sweep_parameters();

// The parameter called `name`; std::invalid_argument when there is none.
const SweepParameter& sweep_parameter(const std::string& name);

// `count` values from `from` to `to`, evenly spaced (log: evenly in log, from, to > 0), the
// ends exactly from and to whatever the rounding of exp and log; count = 1: {from}.
std::vector<double> spaced_values(double from, double to, long long count, bool log);

// The axis the uncertainty runs add (not a [sweep] key): its values index
// SweepInputs::laws, the vehicle law of each cell.
inline constexpr const char* kLawSampleAxis = "law_sample";

// One swept parameter (a name of sweep_parameters(), or kLawSampleAxis) and its values.
struct SweepAxis {
  std::string parameter;
  std::vector<double> values;
  // The class of SweepInputs::traffic whose field it sets, by name; empty: the vehicle, road
  // or case.
  std::string vehicle_class;

  // "speed_m_s", or "speed_m_s[van]" for a class's: how files and messages name the axis.
  std::string label() const {
    return vehicle_class.empty() ? parameter : parameter + "[" + vehicle_class + "]";
  }
};

}  // namespace washboard::sim
