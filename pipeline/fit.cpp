#include "pipeline/fit.h"

#include <exception>
#include <optional>
#include <sstream>
#include <vector>

#include "config/softness.h"
#include "core/input_file.h"
#include "core/interrupt.h"
#include "core/number_text.h"
#include "core/sha256.h"
#include "fit/report_codec.h"
#include "pipeline/code_identity.h"

namespace washboard::app {

std::string consolidation_text(const std::string& data_file) {
  if (data_file.empty()) return fit::synthesize_csv(fit::SynthRecipe{});
  return core::read_input_file(data_file, core::kCsvLimitBytes, "the consolidation data");
}

fit::Dataset parse_consolidation_data(const std::string& text, const std::string& data_file) {
  return fit::parse_consolidation_csv(text, data_file.empty() ? kBuiltinDataName : data_file);
}

fit::FitReport compute_fit(const Config& config, const std::string& data_file) {
  return compute_fit(config, parse_consolidation_data(consolidation_text(data_file), data_file));
}

namespace {

// What fit_consolidation() is given besides the data.
struct FitInputs {
  fit::FitOptions options;
  std::optional<fit::SynthRecipe> truth;
};

FitInputs fit_inputs(const Config& config, const fit::Dataset& data) {
  FitInputs in{config.fit.options, std::nullopt};
  in.options.vehicle_pressure_Pa = contact_pressure_Pa(config.vehicle);
  in.options.stop = &core::interrupt_flag();
  // The truth is known only for data this recipe made: same seed, said so in the header.
  if (data.synthetic) {
    in.truth = load_synth_recipe(config.fit.synth_recipe_file);
    const auto seed = data.metadata.find("seed");
    if (seed == data.metadata.end() || seed->second != std::to_string(in.truth->seed))
      in.truth.reset();
  }
  return in;
}

// Hex floats: exact, as in sim::cell_key.
std::string exact(double v) {
  return core::formatted("%a", v);
}

// A string with its length first: no name can end a field early.
std::string sized(const std::string& s) {
  return std::to_string(s.size()) + ":" + s;
}

std::string exact_list(const std::vector<double>& v) {
  std::string out = std::to_string(v.size()) + ":";
  for (double x : v) out += exact(x) + ",";
  return out;
}

std::string fit_key(const std::string& text, const fit::Dataset& data, const FitInputs& in,
                    const std::string& code_identity) {
  const fit::FitOptions& o = in.options;
  std::ostringstream key;
  key << "fit 1|" << code_identity << "|data=" << core::sha256_hex(text)
      << "|source=" << sized(data.source) << "|exclude=" << exact_list(o.exclude_masses_kg)
      << "|points=" << o.right_points << ',' << o.left_points
      << "|pressure=" << exact(o.vehicle_pressure_Pa) << "|mc=" << o.monte_carlo_realisations << ','
      << o.monte_carlo_seed << "|methods=" << o.methods.size() << ':';
  for (const std::string& m : o.methods) key << sized(m) << ',';
  key << "|width=" << exact(o.global_smooth_min_width_log10c)
      << "|rtol=" << exact(o.global_ode_rtol) << "|truth=";
  if (!in.truth) {
    key << "none";
  } else {
    const fit::SynthRecipe& r = *in.truth;
    key << "masses " << exact_list(r.masses_kg) << " times " << exact_list(r.times_s)
        << " specimen " << exact(r.specimen_diameter_m) << ',' << exact(r.specimen_height_m)
        << " g " << exact(r.gravity_m_s2) << " width " << exact(r.smooth_min_width_log10c)
        << " scale " << exact(r.pressure_scale_Pa);
    for (const fit::QuadraticHighFirst* q :
         {&r.alpha_per_mm, &r.beta_per_mm, &r.gamma_a, &r.gamma_b}) {
      key << " q " << exact((*q)[0]) << ',' << exact((*q)[1]) << ',' << exact((*q)[2]);
    }
    key << " noise " << exact(r.noise_sigma_mm) << " resolution " << exact(r.resolution_mm)
        << " seed " << r.seed << " rtol " << exact(r.ode_rtol) << " soil " << sized(r.soil);
  }
  return key.str();
}

}  // namespace

fit::FitReport compute_fit(const Config& config, const fit::Dataset& data) {
  const FitInputs in = fit_inputs(config, data);
  return fit::fit_consolidation(data, in.options, in.truth ? &*in.truth : nullptr);
}

fit::FitReport cached_fit(const Config& config, const std::string& text,
                          const std::string& data_file, const core::FileCache& cache,
                          bool* from_cache) {
  return cached_fit(config, text, data_file, cache, fit_code_identity(), from_cache);
}

fit::FitReport cached_fit(const Config& config, const std::string& text,
                          const std::string& data_file, const core::FileCache& cache,
                          const std::string& code_identity, bool* from_cache) {
  const fit::Dataset data = parse_consolidation_data(text, data_file);
  const FitInputs in = fit_inputs(config, data);
  const std::string key = fit_key(text, data, in, code_identity);
  if (from_cache) *from_cache = false;
  if (auto hit = cache.get(key)) {
    try {
      fit::FitReport report = fit::decode_report(*hit);
      report.options.stop = in.options.stop;  // as the fresh one's: not data
      if (from_cache) *from_cache = true;
      return report;
    } catch (const std::exception&) {
      // A damaged entry: compute again (and replace it).
    }
  }
  fit::FitReport report = fit::fit_consolidation(data, in.options, in.truth ? &*in.truth : nullptr);
  cache.put(key, fit::encode_report(report));
  return report;
}

}  // namespace washboard::app
