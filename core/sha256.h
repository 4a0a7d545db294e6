#pragma once

#include <memory>
#include <string>
#include <string_view>

namespace washboard::core {

// SHA-256 of `data` as 64 lowercase hex digits.
std::string sha256_hex(std::string_view data);

// SHA-256 of the file at `path`, read in 64 KiB pieces; OutputError when it cannot be read
// (it serves the checks of which outputs are ours).
std::string sha256_of_file(const std::string& path);

// The same digest of data given in pieces (e.g. a header, then pixels, without copying
// them into one string).
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  void update(std::string_view data);
  // 64 lowercase hex digits of everything given so far; the object is then spent.
  std::string hex_digest();

 private:
  struct Context;
  std::unique_ptr<Context> context_;
};

}  // namespace washboard::core
