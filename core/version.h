#pragma once

#include <string>

namespace washboard::core {

// The program's version, "MAJOR.MINOR.PATCH", from the CMake project.
const char* program_version();

// What a cached result is keyed by besides its inputs: the version and the SHA-256 of the
// running executable, so that a rebuilt program whose results may differ never reuses an
// older one's cells (the version alone is not bumped for every change of the code).
const std::string& cache_identity();

}  // namespace washboard::core
