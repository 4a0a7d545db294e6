// The `washboard` command: parses arguments, loads the configuration, calls the stages,
// maps failures to exit codes (0 success, 1 failed computation, 2 bad usage or input).
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "fit/fit.h"
#include "render/error.h"
#include "report/config.h"
#include "report/output_files.h"
#include "report/pipeline.h"
#include "report/report.h"
#include "report/version.h"
#include "sim/solver.h"
#ifdef WASHBOARD_HAVE_MPI
#include "report/mpi_sweep.h"
#endif

namespace {

namespace wr = washboard::report;

constexpr int kFailedComputation = 1;
constexpr int kBadInput = 2;

// Of an MPI run (WASHBOARD_HAVE_MPI); every rank runs the same command, only rank 0 speaks.
int g_rank = 0, g_ranks = 1;

int error(int status, const std::string& message) {
  if (g_rank == 0) std::fprintf(stderr, "washboard: error: %s\n", message.c_str());
  return status;
}

// Options every subcommand that reads a configuration takes.
struct ConfigOptions {
  std::string config_file;
  std::vector<std::string> overrides;

  void add_to(CLI::App& command) {
    command
        .add_option("--config", config_file,
                    "Configuration file (TOML); default: built-in paper values")
        ->check(CLI::ExistingFile);
    command
        .add_option("--set", overrides, "Override a configuration key, KEY=VALUE (VALUE in TOML)")
        ->type_name("KEY=VALUE")
        ->take_all();
  }

  wr::Config load() const { return wr::load_config(config_file, overrides); }
};

struct SimCommand {
  ConfigOptions config;
  std::vector<std::string> cases;
  std::string out_dir;
  int jobs = 0;
  double wavelength_m = 0;
  double damping_kg_s = 0;
  CLI::Option* wavelength = nullptr;

  void add_to(CLI::App& app) {
    CLI::App* cmd = app.add_subcommand(
        "sim", "Run the road model for the configured cases; writes DIR/<case>.json");
    config.add_to(*cmd);
    cmd->add_option("--case", cases, "Run only this case (repeatable)");
    cmd->add_option("--out", out_dir, "Output directory")->required();
    cmd->add_option("--jobs", jobs, "Cases run at once (default: all cores)")
        ->check(CLI::NonNegativeNumber);
    wavelength =
        cmd->add_option("--wavelength", wavelength_m, "Ad-hoc case 'adhoc': wavelength [m]");
    auto* d = cmd->add_option("--damping", damping_kg_s, "Ad-hoc case 'adhoc': damping [kg/s]");
    wavelength->needs(d);
    d->needs(wavelength);
    cmd->callback([this] { run(); });
  }

  void run() const {
    std::vector<std::string> overrides = config.overrides;
    std::vector<std::string> names = cases;
    if (wavelength->count() > 0) {
      // The ad-hoc case goes through the same validation as a configured one; %.17g keeps
      // every digit the user gave.
      char text[160];
      std::snprintf(text, sizeof text,
                    "case=[{name=\"adhoc\", wavelength_m=%.17g, damping_kg_s=%.17g}]", wavelength_m,
                    damping_kg_s);
      overrides.push_back(text);
      names = {"adhoc"};
    }
    const wr::Config c = wr::load_config(config.config_file, overrides);
    for (const auto& path : wr::run_sim(c, names, out_dir, jobs)) std::printf("%s\n", path.c_str());
  }
};

struct SweepCommand {
  ConfigOptions config;
  std::string out_dir;
  wr::SweepRunOptions options;
  bool no_cache = false;
  bool progress = false;

  void add_to(CLI::App& app) {
    CLI::App* cmd = app.add_subcommand(
        "sweep", "Sweep the [sweep] axes (phase diagram); writes DIR/phase.csv, DIR/phase.json");
    config.add_to(*cmd);
    cmd->add_option("--out", out_dir, "Output directory")->required();
    cmd->add_option(
           "--jobs", options.jobs,
           "Worker threads (default: the cores this process may use; under MPI, its share)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_flag("--no-cache", no_cache, "Do not reuse or keep finished cells");
    cmd->add_option("--cache-dir", options.cache_dir,
                    "Cell cache (default: .washboard-cache beside --out)");
    cmd->add_flag("--progress", progress,
                  "Show the progress line even when stderr is not a terminal");
    cmd->callback([this] { run(); });
  }

  void run() {
    const wr::Config c = config.load();
    options.use_cache = !no_cache;
    options.progress = (progress || ::isatty(2)) && g_rank == 0;
    options.rank = g_rank;
    options.ranks = g_ranks;
#ifdef WASHBOARD_HAVE_MPI
    if (options.jobs == 0) options.jobs = wr::mpi::default_jobs();
#endif
    for (const auto& path : wr::run_sweep_command(c, options, out_dir))
      std::printf("%s\n", path.c_str());
  }
};

struct FitCommand {
  ConfigOptions config;
  std::string data_file;
  std::string out_dir;

  void add_to(CLI::App& app) {
    CLI::App* cmd = app.add_subcommand(
        "fit", "Fit the consolidation data (paper method and global-ode); writes DIR/fit.json");
    config.add_to(*cmd);
    cmd->add_option("--data", data_file, "Consolidation CSV (mass_kg,time_s,settlement_mm)")
        ->required();
    cmd->add_option("--out", out_dir, "Output directory")->required();
    cmd->callback([this] {
      std::printf("%s\n", wr::run_fit_command(config.load(), data_file, out_dir).c_str());
    });
  }
};

struct SynthCommand {
  std::string recipe_file;
  std::string out_csv;

  void add_to(CLI::App& app) {
    CLI::App* cmd = app.add_subcommand(
        "synth", "Generate the synthetic consolidation data set (MODEL.md section 3)");
    cmd->add_option(
           "--config", recipe_file,
           "Recipe (TOML [synth] table); default: the built-in one, as samples/synthetic.toml")
        ->check(CLI::ExistingFile);
    cmd->add_option("--out", out_csv, "Output CSV file")->required();
    cmd->callback([this] {
      wr::run_synth_command(recipe_file, out_csv);
      std::printf("%s\n", out_csv.c_str());
    });
  }
};

struct ReportCommand {
  ConfigOptions config;
  wr::ReportOptions options;
  bool no_cache = false;

  void add_to(CLI::App& app) {
    CLI::App* cmd = app.add_subcommand(
        "report", "Fit, simulate, sweep and draw: the HTML report (default out/report)");
    config.add_to(*cmd);
    cmd->add_option("--out", options.out_dir, "Report directory (replaced whole, atomically)")
        ->capture_default_str();
    cmd->add_option("--jobs", options.jobs, "Worker threads (default: all cores)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_flag("--quiet", options.quiet, "No stage lines on stderr");
    cmd->add_flag("--progress", options.progress,
                  "Sweep progress lines even when stderr is not a terminal");
    cmd->add_flag("--single-file", options.single_file,
                  "Embed the figures in index.html (data URIs)");
    cmd->add_flag("--no-cache", no_cache, "Recompute every stage");
    cmd->add_option("--cache-dir", options.cache_dir,
                    "Stage cache (default: .washboard-cache beside --out)");
    cmd->callback([this] { run(); });
  }

  void run() {
    // Without --config, the paper's defaults; the data path then is relative to the
    // current directory: samples/consolidation_synthetic.csv.
    const wr::Config c = config.load();
    options.use_cache = !no_cache;
    options.progress = options.progress || (!options.quiet && ::isatty(2));
    std::printf("%s\n", wr::build_report(c, options).c_str());
  }
};

}  // namespace

int main(int argc, char** argv) {
#ifdef WASHBOARD_HAVE_MPI
  // Before anything else reads argv (MPI_Init may take its own arguments out of it), and
  // alive until main returns, so every exit path below finalises MPI.
  const wr::mpi::Session mpi(argc, argv);
  g_rank = wr::mpi::rank();
  g_ranks = wr::mpi::ranks();
#endif
  CLI::App app{
      "washboard: corrugation of an unpaved road under vehicle weight, from soil data to figures"};
  app.set_version_flag("--version", std::string("washboard ") + wr::program_version());
  app.require_subcommand(1);

  ReportCommand report;
  report.add_to(app);
  SimCommand sim;
  sim.add_to(app);
  SweepCommand sweep;
  sweep.add_to(app);
  FitCommand fit;
  fit.add_to(app);
  SynthCommand synth;
  synth.add_to(app);

  // Every subcommand: a stop request is polled by the long loops and looked at before any
  // output is written, so that SIGINT/SIGTERM end a command with 130 and the old output kept.
  wr::install_interrupt_handlers();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return g_rank == 0 ? app.exit(e) : 0;
  } catch (const CLI::CallForAllHelp& e) {
    return g_rank == 0 ? app.exit(e) : 0;
  } catch (const CLI::CallForVersion& e) {
    return g_rank == 0 ? app.exit(e) : 0;
  } catch (const CLI::ParseError& e) {
    return error(kBadInput, std::string(e.what()) + " (see washboard --help)");
  } catch (const wr::ConfigError& e) {
    return error(kBadInput, e.what());
  } catch (const washboard::fit::InputError& e) {
    return error(kBadInput, e.what());
  } catch (const std::invalid_argument& e) {
    return error(kBadInput, e.what());
  } catch (const wr::Interrupted& e) {
    return error(130, e.what());
  } catch (const washboard::sim::Interrupted& e) {
    return error(130, e.what());
  } catch (const washboard::sim::SolverError& e) {
    return error(kFailedComputation, e.what());
  } catch (const washboard::fit::FitError& e) {
    return error(kFailedComputation, e.what());
  } catch (const wr::OutputError& e) {
    return error(kFailedComputation, e.what());
  } catch (const washboard::render::RenderError& e) {
    return error(kFailedComputation, std::string("drawing a figure failed: ") + e.what());
  } catch (const std::exception& e) {
    return error(kFailedComputation, std::string("internal error: ") + e.what());
  }
  return 0;
}
