#pragma once

#include <stdexcept>
#include <string>

namespace washboard::render {

// One exception type for the stage, so that the program can map every renderer failure
// (bad size, no GL context, unwritable file) to one exit code.
class RenderError : public std::runtime_error {
 public:
  explicit RenderError(const std::string& what) : std::runtime_error("render: " + what) {}
};

}  // namespace washboard::render
