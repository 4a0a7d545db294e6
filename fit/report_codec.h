// A FitReport as bytes and back, losslessly: what the report's stage cache keeps of a fit
// (pipeline/fit.h, docs/architecture.md §6.7). Not fit.json, which leaves out what the page
// draws from memory (the readings, log10 c, the refits) and writes a NaN as null.
#pragma once

#include <string>
#include <string_view>

#include "fit/fit.h"

namespace washboard::fit {

// Every field of `report` as MessagePack of a JSON tree: doubles as float64 (float32 when that
// is exact), so bit for bit, NaN and ±inf included; an absent optional as null, a present
// one as its value (a present NaN sigma is a number, not null). options.stop is not data and
// is not kept.
std::string encode_report(const FitReport& report);

// The report encode_report() encoded, field for field (options.stop nullptr). Throws
// std::runtime_error for bytes that are not one (not MessagePack, truncated, trailing bytes,
// another format or version, a field missing or of another type), never a partial report.
FitReport decode_report(std::string_view bytes);

}  // namespace washboard::fit
