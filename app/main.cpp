// The `washboard` command: parses arguments, loads the configuration, calls the stages,
// maps failures to exit codes (0 success, 1 failed computation, 2 bad usage or input).
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "app/fit_command.h"
#include "app/profile_command.h"
#include "app/sim_command.h"
#include "app/sweep_command.h"
#include "app/synth_command.h"
#include "config/config.h"
#include "core/atomic_file.h"
#include "core/file_cache.h"
#include "core/input_error.h"
#include "core/interrupt.h"
#include "core/memory_tuning.h"
#include "core/version.h"
#include "fit/fit.h"
#include "pipeline/report.h"
#include "render/error.h"
#include "render/gl_context.h"
#include "report/compare.h"
#include "sim/solver.h"
#ifdef WASHBOARD_HAVE_MPI
#include "sim/mpi_sweep.h"
#endif

namespace {

namespace wa = washboard::app;
namespace wc = washboard::core;
namespace wr = washboard::report;

constexpr int kFailedComputation = 1;
constexpr int kBadInput = 2;

// Of an MPI run (WASHBOARD_HAVE_MPI); every rank runs the same command, only rank 0 speaks.
int g_rank = 0, g_ranks = 1;

// A message may quote what a user gave (a token of a file, an argument): it stays one line
// (control characters and NUL escaped, which would otherwise break or cut it) and short (a
// 10 MB token is not echoed whole).
std::string printable(const std::string& message) {
  constexpr std::size_t kMaxLength = 600;
  std::string out;
  for (const char ch : message) {
    const auto u = static_cast<unsigned char>(ch);
    if (u >= ' ' && u != 0x7f) {
      out += ch;
    } else if (ch == '\n') {
      out += "\\n";
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", u);
      out += hex;
    }
  }
  if (out.size() > kMaxLength) {
    const std::size_t omitted = out.size() - kMaxLength;
    out = out.substr(0, kMaxLength - 100) + " [... " + std::to_string(omitted) +
          " characters omitted ...] " + out.substr(out.size() - 100);
  }
  return out;
}

int error(int status, const std::string& message) {
  if (g_rank == 0) std::fprintf(stderr, "washboard: error: %s\n", printable(message).c_str());
  return status;
}

// --jobs: a bound a user can read (CLI::NonNegativeNumber prints DBL_MAX in full).
// Our own words, not CLI11's: CLI11 2.1 says "in range [0 - 4096]" and 2.4 "[0 - 4096]".
CLI::Validator whole_number_range(long long lo, long long hi) {
  return CLI::Validator(
      [lo, hi](const std::string& text) {
        long long v = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec == std::errc() && end == text.data() + text.size() && v >= lo && v <= hi)
          return std::string();
        return "must be a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) +
               " (got '" + text + "')";
      },
      "INT in " + std::to_string(lo) + " to " + std::to_string(hi));
}
const CLI::Validator kJobsRange = whole_number_range(0, 4096);

// --cache-limit-mb for the commands that keep a cache (core::trim_cache).
void add_cache_limit(CLI::App& command, std::uintmax_t& limit_bytes) {
  command
      .add_option_function<std::uint64_t>(
          "--cache-limit-mb", [&limit_bytes](std::uint64_t mb) { limit_bytes = mb * 1'000'000; },
          "Before computing, the least recently used cache entries are removed until the cache "
          "takes at most this many MB (default: " +
              std::to_string(washboard::core::kDefaultCacheLimitBytes / 1'000'000) + ")")
      ->type_name("MB")
      ->check(CLI::Validator(
          [](const std::string& text) {
            std::uint64_t mb = 0;
            const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), mb);
            if (ec == std::errc() && end == text.data() + text.size() && mb >= 1 &&
                mb <= 1'000'000'000)
              return std::string();
            return "must be a whole number of MB from 1 to 1000000000 (got '" + text + "')";
          },
          ""));
}

std::string shortest(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

// A configuration, the warnings its loading gave printed (by rank 0, as errors are).
wa::Config load_config(const std::string& file, const std::vector<std::string>& overrides) {
  wa::Config c = wa::load_config(file, overrides);
  if (g_rank == 0) {
    for (const std::string& w : c.warnings) {
      std::fprintf(stderr, "washboard: warning: %s\n", printable(w).c_str());
    }
  }
  return c;
}

// A backend this build does not have is bad usage (exit 2), said before any work.
void check_backend_compiled(washboard::render::GlBackend backend, const std::string& where) {
  namespace rd = washboard::render;
  const auto compiled = rd::compiled_gl_backends();
  if (backend == rd::GlBackend::kAuto ||
      std::find(compiled.begin(), compiled.end(), backend) != compiled.end())
    return;
  std::string list;
  for (rd::GlBackend b : compiled) list += (list.empty() ? "" : ", ") + rd::gl_backend_name(b);
  throw wa::ConfigError(where + ": GL backend " + rd::gl_backend_name(backend) +
                        " is not in this build (it has: " + (list.empty() ? "none" : list) +
                        "); choose auto or one of those");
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

  wa::Config load() const { return load_config(config_file, overrides); }
};

struct SimCommand {
  ConfigOptions config;
  std::vector<std::string> cases;
  std::string out_dir;
  int jobs = 0;
  double wavelength_m = 0;
  double damping_kg_s = 0;
  bool progress = false;
  CLI::Option* wavelength = nullptr;

  void add_to(CLI::App& app) {
    CLI::App* cmd = app.add_subcommand(
        "sim", "Run the road model for the configured cases; writes DIR/<case>.json");
    config.add_to(*cmd);
    cmd->add_option("--case", cases, "Run only this case (repeatable)");
    cmd->add_option("--out", out_dir, "Output directory")->required();
    cmd->add_option("--jobs", jobs, "Cases run at once (default: all cores)")->check(kJobsRange);
    cmd->add_flag("--progress", progress,
                  "Show the road time reached even when stderr is not a terminal");
    wavelength =
        cmd->add_option("--wavelength", wavelength_m, "Ad-hoc case 'adhoc': wavelength [m]");
    auto* d = cmd->add_option("--damping", damping_kg_s, "Ad-hoc case 'adhoc': damping [kg/s]");
    wavelength->needs(d);
    d->needs(wavelength);
    // The ad-hoc case is the only one run: a --case beside it would be silently ignored.
    wavelength->excludes(cmd->get_option("--case"));
    cmd->callback([this] { run(); });
  }

  void run() const {
    std::vector<std::string> overrides = config.overrides;
    std::vector<std::string> names = cases;
    if (wavelength->count() > 0) {
      // Checked here so that the message names the option the user typed, not the
      // configuration text it becomes.
      if (!(std::isfinite(wavelength_m) && wavelength_m > 0)) {
        throw wa::ConfigError("--wavelength must be a finite number > 0 [m] (got " +
                              shortest(wavelength_m) + ")");
      }
      if (!(std::isfinite(damping_kg_s) && damping_kg_s >= 0)) {
        throw wa::ConfigError("--damping must be a finite number >= 0 [kg/s] (got " +
                              shortest(damping_kg_s) + ")");
      }
      // The ad-hoc case goes through the same validation as a configured one; %.17g keeps
      // every digit the user gave.
      char text[160];
      std::snprintf(text, sizeof text,
                    "case=[{name=\"adhoc\", wavelength_m=%.17g, damping_kg_s=%.17g}]", wavelength_m,
                    damping_kg_s);
      overrides.push_back(text);
      names = {"adhoc"};
    }
    const wa::Config c = load_config(config.config_file, overrides);
    const bool show = (progress || ::isatty(2)) && g_rank == 0;
    for (const auto& written : wa::run_sim(c, names, out_dir, jobs, show, g_rank == 0))
      std::printf("%s\n%s\n", written.path.c_str(), written.summary.c_str());
  }
};

struct SweepCommand {
  ConfigOptions config;
  std::string out_dir;
  wa::SweepRunOptions options;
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
        ->check(kJobsRange);
    cmd->add_flag("--no-cache", no_cache, "Do not reuse or keep finished cells");
    cmd->add_option("--cache-dir", options.cache_dir,
                    "Cell cache (default: .washboard-cache beside --out)");
    add_cache_limit(*cmd, options.cache_limit_bytes);
    cmd->add_flag("--progress", progress,
                  "Show the progress line even when stderr is not a terminal");
    cmd->callback([this] { run(); });
  }

  void run() {
    const wa::Config c = config.load();
    options.use_cache = !no_cache;
    options.progress = (progress || ::isatty(2)) && g_rank == 0;
    options.rank = g_rank;
    options.ranks = g_ranks;
#ifdef WASHBOARD_HAVE_MPI
    if (options.jobs == 0) options.jobs = washboard::sim::mpi::default_jobs();
#endif
    for (const auto& path : wa::run_sweep_command(c, options, out_dir))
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
      wc::install_interrupt_handlers();
      std::printf("%s\n", wa::run_fit_command(config.load(), data_file, out_dir).c_str());
    });
  }
};

struct SynthCommand {
  std::string recipe_file;
  std::string out_csv;

  void add_to(CLI::App& app) {
    CLI::App* cmd = app.add_subcommand(
        "synth", "Generate the synthetic consolidation data set (docs/model.md §4)");
    cmd->add_option(
           "--config", recipe_file,
           "Recipe (TOML [synth] table); default: the built-in one, as samples/synthetic.toml")
        ->check(CLI::ExistingFile);
    cmd->add_option("--out", out_csv, "Output CSV file; - for standard output")->required();
    cmd->callback([this] {
      // The file name follows on stdout only when the data did not go there.
      const bool to_stdout = out_csv == "-" || wc::is_standard_output(out_csv);
      wa::run_synth_command(recipe_file, out_csv);
      if (!to_stdout) std::printf("%s\n", out_csv.c_str());
    });
  }
};

struct ReportCommand {
  ConfigOptions config;
  wa::ReportOptions options;
  bool no_cache = false;
  std::string gl_backend;

  void add_to(CLI::App& app) {
    CLI::App* cmd = app.add_subcommand(
        "report", "Fit, simulate, sweep and draw: the HTML report (default out/report)");
    config.add_to(*cmd);
    cmd->add_option("--out", options.out_dir,
                    "Report directory: replaced whole, atomically, if new, empty or a report "
                    "(holds .washboard-report); anything else is refused")
        ->capture_default_str();
    cmd->add_option("--jobs", options.jobs, "Worker threads (default: all cores)")
        ->check(kJobsRange);
    cmd->add_flag("--quiet", options.quiet, "No stage lines on stderr");
    cmd->add_flag("--progress", options.progress,
                  "Sweep progress lines even when stderr is not a terminal");
    cmd->add_flag("--single-file", options.single_file,
                  "Embed the figures in index.html (data URIs)");
    cmd->add_flag("--no-cache", no_cache, "Recompute every stage");
    cmd->add_option("--cache-dir", options.cache_dir,
                    "Stage cache (default: .washboard-cache beside --out)");
    add_cache_limit(*cmd, options.cache_limit_bytes);
    cmd->add_option("--gl-backend", gl_backend,
                    "GL backend for the figures: auto, osmesa or egl (default: render.backend)")
        ->check(CLI::IsMember({"auto", "osmesa", "egl"}));
    cmd->callback([this] { run(); });
  }

  void run() {
    // Without --config, the paper's defaults and the built-in synthetic data: the default
    // job needs no file and runs from any directory.
    const wa::Config c = config.load();
    options.use_cache = !no_cache;
    options.progress = options.progress || (!options.quiet && ::isatty(2));
    const auto backend =
        *washboard::render::parse_gl_backend(gl_backend.empty() ? c.render.backend : gl_backend);
    check_backend_compiled(backend, gl_backend.empty() ? "render.backend" : "--gl-backend");
    washboard::render::select_gl_backend(backend);
    const wa::ReportOutcome r = wa::build_report(c, options);
    std::printf("%s\n", r.out_dir.c_str());
    if (r.failures.empty()) return;
    std::fflush(stdout);
    std::string list;
    for (const std::string& f : r.failures) list += (list.empty() ? "" : "; ") + f;
    status = error(kFailedComputation,
                   r.out_dir + ": written, but " + std::to_string(r.failures.size()) +
                       (r.failures.size() == 1 ? " run or check" : " runs or checks") +
                       " of the report failed (its findings and summary.json list them): " + list);
  }
  int status = 0;
};

struct ProfileCommand {
  wa::ProfileCommandOptions options;
  std::string x_unit = "m", z_unit = "mm", band;

  void add_to(CLI::App& app) {
    CLI::App* cmd = app.add_subcommand(
        "profile",
        "Analyse a measured longitudinal road profile: RMS, PSD (ISO 8608 units), dominant "
        "wavelength, ISO 8608 class, IRI; writes DIR/profile.json, DIR/profile.png, DIR/psd.png");
    cmd->add_option("--data", options.data_file,
                    "Profile: two columns, distance and height (whitespace, tabs or commas; "
                    "optional header; # comments)")
        ->required();
    cmd->add_option("--x-unit", x_unit, "Unit of the distance column")
        ->check(CLI::IsMember({"m", "mm"}))
        ->capture_default_str();
    cmd->add_option("--z-unit", z_unit, "Unit of the height column")
        ->check(CLI::IsMember({"m", "mm"}))
        ->capture_default_str();
    CLI::Option* periodic =
        cmd->add_flag("--periodic", options.analysis.periodic,
                      "The profile is one lap of a loop track: analysed whole, no window");
    cmd->add_flag("--resample", options.read.resample,
                  "Interpolate an unevenly spaced profile onto an even grid (default: refuse "
                  "steps more than 1 % off the median step)");
    cmd->add_option("--band", band,
                    "Wavelengths searched for the dominant one, MIN_M,MAX_M [m] (default 0.2,2)")
        ->type_name("MIN_M,MAX_M");
    cmd->add_option("--segment-points", options.analysis.segment_points,
                    "Welch segment of an open stretch [points] (default: the longest power of "
                    "two giving at least 8 half-overlapping segments, or more to span twice "
                    "the band's longest wavelength; a profile too short for 2 such segments "
                    "is analysed whole, Hann-windowed)")
        ->check(whole_number_range(8, 1 << 30))
        ->excludes(periodic);
    cmd->add_option("--out", options.out_dir, "Output directory")->required();
    cmd->callback([this] {
      options.read.x_unit = washboard::profile::parse_length_unit(x_unit);
      options.read.z_unit = washboard::profile::parse_length_unit(z_unit);
      if (!band.empty()) wa::parse_band(band, options.analysis);
      options.warn = [](const std::string& w) {
        if (g_rank == 0) std::fprintf(stderr, "washboard: warning: %s\n", printable(w).c_str());
      };
      const wa::ProfileOutcome r = wa::run_profile_command(options);
      if (!r.note.empty()) std::printf("washboard: note: %s\n", printable(r.note).c_str());
      for (const auto& path : r.paths) std::printf("%s\n", path.c_str());
    });
  }
};

// The callback keeps the verdict (0 same, 1 changed, 2 bad input) for main to return.
struct CompareCommand {
  wr::CompareOptions options;
  int status = 0;

  void add_to(CLI::App& app) {
    CLI::App* cmd = app.add_subcommand(
        "compare",
        "Compare two reports (directories or summary.json): figures by pixels, cases, phase "
        "maps, fits; writes DIR/index.html and DIR/compare.json; exit 0 same, 1 changed, 2 bad "
        "input");
    cmd->add_option("BASELINE", options.baseline, "The accepted report")->required();
    cmd->add_option("NEW", options.candidate, "The report to check")->required();
    cmd->add_option("--out", options.out_dir, "Output directory (replaced whole)")->required();
    cmd->add_option("--figure-rms", options.figure_rms,
                    "A figure counts as changed above this RMS difference (0-255)")
        ->capture_default_str()
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--sigma", options.sigma,
                    "A fit estimate counts as changed above this many of its sigma")
        ->capture_default_str()
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--growth-rel", options.growth_rel,
                    "A case's G(T)/G(0) counts as changed above this relative change")
        ->capture_default_str()
        ->check(CLI::NonNegativeNumber);
    cmd->callback([this] {
      const wr::CompareResult r = wr::run_compare(options);
      std::printf("%s\n%s\n", r.summary.c_str(), r.index_html.c_str());
      if (!r.bad_input.empty()) error(kBadInput, r.bad_input);
      status = r.status;
    });
  }
};

}  // namespace

int main(int argc, char** argv) {
  wc::keep_freed_memory();
#ifdef WASHBOARD_HAVE_MPI
  // Before anything else reads argv (MPI_Init may take its own arguments out of it), and
  // alive until main returns, so every exit path below finalises MPI.
  const washboard::sim::mpi::Session mpi(argc, argv);
  g_rank = washboard::sim::mpi::rank();
  g_ranks = washboard::sim::mpi::ranks();
#endif
  CLI::App app{
      "washboard: corrugation of an unpaved road under vehicle weight, from soil data to figures"};
  app.set_version_flag("--version", std::string("washboard ") + wc::program_version());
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
  CompareCommand compare;
  compare.add_to(app);
  ProfileCommand profile;
  profile.add_to(app);

  // CLI11 would answer "A subcommand is required" to a mistyped one.
  const auto subcommands = app.get_subcommands([](CLI::App*) { return true; });
  const auto is_subcommand = [&](const char* word) {
    return std::any_of(subcommands.begin(), subcommands.end(),
                       [&](const CLI::App* sub) { return sub->get_name() == word; });
  };
  if (argc > 1 && argv[1][0] != '-' && !is_subcommand(argv[1])) {
    std::string names;
    for (const CLI::App* sub : subcommands) names += (names.empty() ? "" : ", ") + sub->get_name();
    return error(kBadInput, std::string("unknown command '") + argv[1] + "' (commands: " + names +
                                "; see washboard --help)");
  }
  // Every subcommand: a stop request is polled by the long loops and looked at before any
  // output is written, so that SIGINT/SIGTERM end a command with 130 and the old output kept.
  wc::install_interrupt_handlers();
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
  } catch (const wa::ConfigError& e) {
    return error(kBadInput, e.what());
  } catch (const wc::InputError& e) {
    return error(kBadInput, e.what());
  } catch (const std::invalid_argument& e) {
    return error(kBadInput, e.what());
  } catch (const wc::Interrupted& e) {
    return error(130, e.what());
  } catch (const washboard::sim::SolverError& e) {
    return error(kFailedComputation, e.what());
  } catch (const washboard::fit::FitError& e) {
    return error(kFailedComputation, e.what());
  } catch (const wc::OutputError& e) {
    return error(kFailedComputation, e.what());
  } catch (const washboard::render::RenderError& e) {
    return error(kFailedComputation, std::string("drawing a figure failed: ") + e.what());
  } catch (const std::filesystem::filesystem_error& e) {
    // A directory that cannot be made or listed: the path and the system's reason.
    return error(kFailedComputation, e.path1().string() + ": " + e.code().message());
  } catch (const std::exception& e) {
    return error(kFailedComputation, std::string("internal error: ") + e.what());
  }
  return report.status != 0 ? report.status : compare.status;
}
