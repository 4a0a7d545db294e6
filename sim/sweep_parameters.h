// The parameters a sweep may vary: one list, which the sweep sets and the configuration
// validates [sweep] against. Plain data: no solver behind it.
#pragma once

#include <string>
#include <vector>

#include "sim/parameters.h"

namespace washboard::sim {

// A numeric key of [vehicle], [road] or [[case]] that a sweep may vary.
struct SweepParameter {
  const char* name;
  bool positive;                             // its values must be > 0 (else >= 0)
  double* (*field)(Vehicle&, Road&, Case&);  // where a value goes
};

// Every parameter a sweep may vary, in the order the configuration lists [sweep]'s keys.
const std::vector<SweepParameter>& sweep_parameters();

// The parameter called `name`; std::invalid_argument when there is none.
const SweepParameter& sweep_parameter(const std::string& name);

// One swept parameter (a name of sweep_parameters()) and its values.
struct SweepAxis {
  std::string parameter;
  std::vector<double> values;
};

}  // namespace washboard::sim
