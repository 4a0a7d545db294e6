// core::write_outputs and its ledger: a file is replaced only while its size and SHA-256
// match what washboard wrote; a crash between the ledger and the renames leaves a match.
#include "catch.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "core/owned_files.h"
#include "core/sha256.h"

namespace wc = washboard::core;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path fresh(const std::string& name) {
  const fs::path dir = fs::path(WASHBOARD_TEST_OUTPUT_DIR) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

const auto kChosen = wc::OutputKind::kChosenName;

}  // namespace

TEST_CASE("owned files: replaced while they match the ledger, refused once changed", "[core]") {
  const fs::path dir = fresh("core-owned-files");
  const std::string a = (dir / "a.json").string();
  wc::write_outputs({{a, "one\n"}}, kChosen);
  wc::write_outputs({{a, "two\n"}}, kChosen);
  CHECK(slurp(a) == "two\n");
  const std::string ledger = slurp(dir / wc::kLedgerName);
  CHECK(ledger.find(wc::sha256_hex("two\n") + " 4 a.json\n") != std::string::npos);
  CHECK(ledger.find(wc::sha256_hex("one\n")) == std::string::npos);

  std::ofstream(a, std::ios::app) << "x";  // same name, another size
  CHECK_THROWS_AS(wc::check_outputs({a}, kChosen), wc::OutputRefused);
  std::ofstream(a, std::ios::trunc) << "tw0\n";  // same size, other bytes
  CHECK_THROWS_AS(wc::write_outputs({{a, "three\n"}}, kChosen), wc::OutputRefused);
  CHECK(slurp(a) == "tw0\n");
  // An output named as the ledger would be overwritten by it.
  CHECK_THROWS_AS(wc::write_outputs({{(dir / wc::kLedgerName).string(), "data\n"}},
                                    wc::OutputKind::kNamedByUser),
                  wc::OutputRefused);
  CHECK(slurp(dir / wc::kLedgerName).rfind(wc::kLedgerLine, 0) == 0);
}

TEST_CASE("owned files: a crash after the ledger and before the renames leaves a match", "[core]") {
  const fs::path dir = fresh("core-owned-files-crash");
  const std::string a = (dir / "a.csv").string();
  wc::write_outputs({{a, "old\n"}}, kChosen);
  // The ledger as write_outputs leaves it before renaming: the old file and the new one.
  std::ofstream(dir / wc::kLedgerName, std::ios::app) << wc::sha256_hex("new!\n") << " 5 a.csv\n";
  CHECK_NOTHROW(wc::check_outputs({a}, kChosen));  // the old file still matches
  std::ofstream(a, std::ios::trunc) << "new!\n";   // as if the rename had happened
  CHECK_NOTHROW(wc::check_outputs({a}, kChosen));
  wc::write_outputs({{a, "newer\n"}}, kChosen);
  const std::string ledger = slurp(dir / wc::kLedgerName);
  CHECK(ledger.find(" a.csv\n") == ledger.rfind(" a.csv\n"));  // one entry again
}

TEST_CASE("owned files: two writers into one directory keep each other's entries", "[core]") {
  const fs::path dir = fresh("core-owned-files-two");
  std::vector<std::thread> writers;
  for (int w = 0; w < 2; ++w) {
    writers.emplace_back([&, w] {
      for (int i = 0; i < 20; ++i) {
        const std::string name = "w" + std::to_string(w) + "-" + std::to_string(i) + ".json";
        wc::write_outputs({{(dir / name).string(), name}}, kChosen);
      }
    });
  }
  for (std::thread& t : writers) t.join();
  for (int w = 0; w < 2; ++w) {
    for (int i = 0; i < 20; ++i) {
      const std::string name = "w" + std::to_string(w) + "-" + std::to_string(i) + ".json";
      CHECK_NOTHROW(wc::check_outputs({(dir / name).string()}, kChosen));
    }
  }
}
