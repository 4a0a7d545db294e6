#include <CLI/CLI.hpp>

#include "report/version.h"

int main(int argc, char** argv) {
  CLI::App app{"washboard: corrugation of an unpaved road, from soil data to figures"};
  app.set_version_flag("--version", std::string("washboard ") + washboard::report::program_version());
  CLI11_PARSE(app, argc, argv);
  return 0;
}
