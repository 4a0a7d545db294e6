// The one bad-input error of every stage: a data file, a recipe, a fit.json, a profile, the
// build's environment. The program prints "washboard: error: <what()>" and exits with status
// 2 (it is a std::invalid_argument, as every bad-input error main() maps to 2).
#pragma once

#include <stdexcept>
#include <string>

namespace washboard::core {

// what() is "FILE:LINE: msg", or "FILE: msg" when no single line is to blame (line 0).
class InputError : public std::invalid_argument {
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

}  // namespace washboard::core
