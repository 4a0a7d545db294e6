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

// A class of a traffic as a sweep axis names it: its own name, and its speed distribution's
// (empty: a class of its own; sim/sweep.h SweptClass::group).
struct SweepClassName {
  std::string name;
  std::string group;
};

// The rules a sweep axis of a known parameter keeps, one place for the configuration (which
// words each refusal with the key's line) and for run_sweep (std::invalid_argument). In the
// order checked:
enum class AxisProblem {
  kOk,
  kNeedsClass,          // no class, but the parameter is a class's only (share)
  kNotClassField,       // a class, but the parameter is the case's or the road's
  kNoClasses,           // a class, but the traffic has none (one vehicle)
  kNoSuchClass,         // a class that no class of the traffic, nor a group, is called
  kGroupSpeed,          // a speed axis naming a speed distribution: its speeds are its nodes'
  kShareWithoutOthers,  // a share axis naming every class: no other share to rescale
  kShareOutOfRange,     // a share value outside [0, 1] (AxisCheck::value)
};
struct AxisCheck {
  AxisProblem problem = AxisProblem::kOk;
  double value = 0;  // kShareOutOfRange: the first value outside
};
// std::invalid_argument for an unknown parameter (sweep_parameter).
AxisCheck check_sweep_axis(const SweepAxis& axis, const std::vector<SweepClassName>& traffic);

}  // namespace washboard::sim
