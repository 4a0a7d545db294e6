#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace washboard::fit {

// "1 load", "2 loads": a count with its noun in the right number (plural: singular + "s"
// unless given).
std::string count_noun(long n, std::string_view singular, std::string_view plural = {});

// Bad input data. The program prints "washboard: error: <what()>" and exits with status 2;
// what() is "FILE:LINE: msg", or "FILE: msg" when no single line is to blame (line 0).
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string msg);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& message() const { return msg_; }

 private:
  std::string file_;
  int line_;
  std::string msg_;
};

// A computation that failed on valid input (non-convergence, a non-finite truth, ...):
// exit status 1, the message says what, where and why.
class FitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace washboard::fit
