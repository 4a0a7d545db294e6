// What a cached result is keyed by besides its inputs: the identity of the code that computes
// it (docs/architecture.md §6.7), so that a rebuilt program reuses a result only when the code
// that made it is the same, and a change to the renderer or the page reuses every one.
#pragma once

#include <string>

namespace washboard::app {

// "washboard <version> sim <SHA-256>": the SHA-256 of sim/'s sources, of every file they
// include (core/, profile/) and of the compiler, its version and flags, written at build
// time by cmake/code_identity.cmake. Keys the case runs (pipeline/case_cache.h) and the sweep
// cells (sim::SweepOptions::cache_salt), all of which sim computes.
const std::string& sim_code_identity();

// "washboard <version> fit <SHA-256>": the same for the code that computes the fit (fit/'s and
// law/'s sources and what they include, their compile options and definitions, the Ceres,
// Eigen and nlohmann_json versions). Keys the report's cached fit (pipeline/fit.h).
const std::string& fit_code_identity();

}  // namespace washboard::app
