#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

#include "core/input_error.h"

namespace washboard::fit {

// "1 load", "2 loads": a count with its noun in the right number (plural: singular + "s"
// unless given).
std::string count_noun(long n, std::string_view singular, std::string_view plural = {});

// Bad input data: the program's one input error (core/input_error.h), exit status 2.
using InputError = core::InputError;

// A computation that failed on valid input (non-convergence, a non-finite truth, ...):
// exit status 1, the message says what, where and why.
class FitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace washboard::fit
