// What the stage-cache tests (tests/pipeline/) read of a cache directory: its entries and
// the key each is stored under.
#pragma once

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace washboard::testing {

// An empty directory of the tests' output, made afresh.
inline std::filesystem::path fresh(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(WASHBOARD_TEST_OUTPUT_DIR) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// The cache entries (*.entry) in `dir`, none when it does not exist.
inline std::vector<std::filesystem::path> entries(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  if (!std::filesystem::exists(dir)) return out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() == ".entry") out.push_back(e.path());
  }
  return out;
}

// The key an entry is stored under (core/file_cache.cpp's layout: a magic line, then
// "KEYLENGTH VALUELENGTH SHA256\n", the key, the value).
inline std::string key_of(const std::filesystem::path& entry) {
  std::ifstream in(entry, std::ios::binary);
  const std::string all{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const std::size_t header = all.find('\n') + 1, eol = all.find('\n', header);
  const std::size_t key_length = std::stoul(all.substr(header, eol - header));
  return all.substr(eol + 1, key_length);
}

}  // namespace washboard::testing
