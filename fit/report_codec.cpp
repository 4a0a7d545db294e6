#include "fit/report_codec.h"

#include <climits>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

namespace washboard::fit {

namespace {

using nlohmann::json;

// The format's name and version: a tree of another kind or version is not decoded.
constexpr const char* kFormat = "washboard fit report 1";

[[noreturn]] void damaged(const std::string& what) {
  throw std::runtime_error("not an encoded fit report: " + what);
}

// ---- encoding ----

json doubles(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(x);
  return a;
}

template <std::size_t N>
json doubles(const std::array<double, N>& v) {
  json a = json::array();
  for (double x : v) a.push_back(x);
  return a;
}

json matrix(const Matrix& m) {
  json rows = json::array();
  for (const auto& r : m) rows.push_back(doubles(r));
  return rows;
}

json optional_matrix(const std::optional<Matrix>& m) {
  return m ? matrix(*m) : json(nullptr);
}

json estimate(const Estimate& e) {
  return json::array({e.value, e.sigma ? json(*e.sigma) : json(nullptr)});
}

json law_parameters(const law::SoftnessLaw& l) {
  return doubles(l.parameters());
}

json statistics(const FitStatistics& s) {
  return {{"status", s.status},
          {"message", s.message},
          {"covariance_scaling", s.covariance_scaling},
          {"points", s.points},
          {"parameters", s.parameters},
          {"iterations", s.iterations},
          {"chi2", s.chi2},
          {"reduced_chi2", s.reduced_chi2},
          {"aic", s.aic},
          {"bic", s.bic},
          {"parameter_names", s.parameter_names},
          {"correlation", matrix(s.correlation)}};
}

json line_fit(const LineFit& l) {
  return {{"slope", l.slope},
          {"intercept", l.intercept},
          {"covariance", l.covariance ? doubles(*l.covariance) : json(nullptr)},
          {"dH_min_mm", l.dH_min_mm},
          {"dH_max_mm", l.dH_max_mm},
          {"statistics", statistics(l.statistics)}};
}

json load_result(const LoadResult& l) {
  // Columns, not an object per reading or point: a logger's load has 10^5 of them.
  json time = json::array(), settlement = json::array(), line = json::array();
  for (const Reading& r : l.readings) {
    time.push_back(r.time_s);
    settlement.push_back(r.settlement_mm);
    line.push_back(r.line);
  }
  json dH = json::array(), c = json::array(), log10_c = json::array(), interval = json::array();
  json right = json::array(), left = json::array();
  for (const SoftnessPoint& p : l.points) {
    dH.push_back(p.dH_mid_mm);
    c.push_back(p.c_m_per_Pa_s);
    log10_c.push_back(p.log10_c);
    interval.push_back(p.interval);
    right.push_back(p.right);
    left.push_back(p.left);
  }
  return {{"mass_kg", l.mass_kg},
          {"pressure_Pa", l.pressure_Pa},
          {"excluded", l.excluded},
          {"first_line", l.first_line},
          {"readings",
           {{"time_s", std::move(time)},
            {"settlement_mm", std::move(settlement)},
            {"line", std::move(line)}}},
          {"points",
           {{"dH_mid_mm", std::move(dH)},
            {"c_m_per_Pa_s", std::move(c)},
            {"log10_c", std::move(log10_c)},
            {"interval", std::move(interval)},
            {"right", std::move(right)},
            {"left", std::move(left)}}},
          {"dropped", l.dropped},
          {"right", line_fit(l.right)},
          {"left", line_fit(l.left)},
          {"model_settlement_mm", doubles(l.model_settlement_mm)},
          {"alpha", estimate(l.alpha)},
          {"beta", estimate(l.beta)},
          {"gamma_a", estimate(l.gamma_a)},
          {"gamma_b", estimate(l.gamma_b)},
          {"dHc_mm", estimate(l.dHc_mm)}};
}

json pressure_law(const PressureLaw& p) {
  return {{"parameter", p.parameter},
          {"pressure_scale_Pa", p.pressure_scale_Pa},
          {"coefficients_P", doubles(p.coefficients_P)},
          {"coefficients_p", doubles(p.coefficients_p)},
          {"covariance_P", optional_matrix(p.covariance_P)},
          {"covariance_p", optional_matrix(p.covariance_p)},
          {"masses_kg", doubles(p.masses_kg)},
          {"statistics", statistics(p.statistics)}};
}

json vehicle_estimate(const VehicleEstimate& v) {
  return {{"pressure_Pa", v.pressure_Pa},
          {"alpha", estimate(v.alpha)},
          {"beta", estimate(v.beta)},
          {"gamma_a", estimate(v.gamma_a)},
          {"gamma_b", estimate(v.gamma_b)},
          {"dHc_mm", estimate(v.dHc_mm)},
          {"covariance", optional_matrix(v.covariance)}};
}

json monte_carlo(const MonteCarloSummary& m) {
  json refits = json::array();
  for (const auto& r : m.refits) refits.push_back(doubles(r));
  return {{"realisations", m.realisations},
          {"failed", m.failed},
          {"seed", m.seed},
          {"mean", doubles(m.mean)},
          {"sigma", doubles(m.sigma)},
          {"sigma_robust", doubles(m.sigma_robust)},
          {"refits", std::move(refits)},
          {"wall_s", m.wall_s}};
}

json method_result(const MethodResult& m) {
  json loads = json::array(), plaws = json::array();
  for (const LoadResult& l : m.loads) loads.push_back(load_result(l));
  for (const PressureLaw& p : m.plaws) plaws.push_back(pressure_law(p));
  return {{"name", m.name},
          {"description", m.description},
          {"status", m.status},
          {"failure", m.failure},
          {"loads", std::move(loads)},
          {"plaws", std::move(plaws)},
          {"vehicle", vehicle_estimate(m.vehicle)},
          {"statistics", statistics(m.statistics)},
          {"monte_carlo", m.monte_carlo ? monte_carlo(*m.monte_carlo) : json(nullptr)},
          {"wall_s", m.wall_s}};
}

json options_json(const FitOptions& o) {
  return {{"exclude_masses_kg", doubles(o.exclude_masses_kg)},
          {"right_points", o.right_points},
          {"left_points", o.left_points},
          {"vehicle_pressure_Pa", o.vehicle_pressure_Pa},
          {"monte_carlo_realisations", o.monte_carlo_realisations},
          {"monte_carlo_seed", o.monte_carlo_seed},
          {"methods", o.methods},
          {"global_smooth_min_width_log10c", o.global_smooth_min_width_log10c},
          {"global_ode_rtol", o.global_ode_rtol}};
}

json truth_json(const TruthSummary& t) {
  json loads = json::array();
  for (const auto& l : t.loads) {
    loads.push_back({{"mass_kg", l.mass_kg},
                     {"pressure_Pa", l.pressure_Pa},
                     {"parameters", law_parameters(l.parameters)}});
  }
  return {{"loads", std::move(loads)},
          {"vehicle", law_parameters(t.vehicle)},
          {"vehicle_pressure_Pa", t.vehicle_pressure_Pa},
          {"seed", t.seed}};
}

// ---- decoding: every field is required, of its type ----

const json& field(const json& j, const char* name) {
  if (!j.is_object()) damaged(std::string("an object was expected holding '") + name + "'");
  const auto it = j.find(name);
  if (it == j.end()) damaged(std::string("'") + name + "' is missing");
  return *it;
}

const json& array(const json& j, const char* what) {
  if (!j.is_array()) damaged(std::string(what) + " is not an array");
  return j;
}

double real(const json& j, const char* what) {
  // encode_report writes every double as a float: an integer here is another tree's.
  if (!j.is_number_float()) damaged(std::string(what) + " is not a float");
  return j.get<double>();
}

double real_field(const json& j, const char* name) {
  return real(field(j, name), name);
}

int integer(const json& j, const char* what) {
  // MessagePack keeps a non-negative int as unsigned.
  if (j.is_number_unsigned()) {
    if (j.get<std::uint64_t>() <= std::uint64_t(INT_MAX)) return int(j.get<std::uint64_t>());
  } else if (j.is_number_integer()) {
    const std::int64_t v = j.get<std::int64_t>();
    if (v >= INT_MIN && v <= INT_MAX) return int(v);
  }
  damaged(std::string(what) + " is not an int");
}

int integer_field(const json& j, const char* name) {
  return integer(field(j, name), name);
}

std::uint64_t unsigned_field(const json& j, const char* name) {
  const json& v = field(j, name);
  if (!v.is_number_unsigned()) damaged(std::string(name) + " is not an unsigned integer");
  return v.get<std::uint64_t>();
}

bool boolean(const json& j, const char* what) {
  if (!j.is_boolean()) damaged(std::string(what) + " is not a boolean");
  return j.get<bool>();
}

std::string text(const json& j, const char* name) {
  const json& v = field(j, name);
  if (!v.is_string()) damaged(std::string(name) + " is not a string");
  return v.get<std::string>();
}

std::vector<std::string> texts(const json& j, const char* name) {
  std::vector<std::string> out;
  for (const json& v : array(field(j, name), name)) {
    if (!v.is_string()) damaged(std::string(name) + " holds a non-string");
    out.push_back(v.get<std::string>());
  }
  return out;
}

std::vector<double> real_vector(const json& j, const char* what) {
  std::vector<double> out;
  out.reserve(array(j, what).size());
  for (const json& v : j) out.push_back(real(v, what));
  return out;
}

template <std::size_t N>
std::array<double, N> real_array(const json& j, const char* what) {
  if (array(j, what).size() != N) damaged(std::string(what) + " has not its length");
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = real(j[i], what);
  return out;
}

Matrix matrix_of(const json& j, const char* what) {
  Matrix out;
  for (const json& row : array(j, what)) out.push_back(real_vector(row, what));
  return out;
}

std::optional<Matrix> optional_matrix_of(const json& j, const char* what) {
  if (j.is_null()) return std::nullopt;
  return matrix_of(j, what);
}

Estimate estimate_of(const json& j, const char* what) {
  if (array(j, what).size() != 2) damaged(std::string(what) + " is not an estimate");
  Estimate e;
  e.value = real(j[0], what);
  if (!j[1].is_null()) e.sigma = real(j[1], what);
  return e;
}

Estimate estimate_field(const json& j, const char* name) {
  return estimate_of(field(j, name), name);
}

law::SoftnessLaw law_of(const json& j, const char* what) {
  return law::SoftnessLaw::from_parameters(real_array<4>(j, what));
}

FitStatistics statistics_of(const json& j) {
  FitStatistics s;
  s.status = text(j, "status");
  s.message = text(j, "message");
  s.covariance_scaling = text(j, "covariance_scaling");
  s.points = integer_field(j, "points");
  s.parameters = integer_field(j, "parameters");
  s.iterations = integer_field(j, "iterations");
  s.chi2 = real_field(j, "chi2");
  s.reduced_chi2 = real_field(j, "reduced_chi2");
  s.aic = real_field(j, "aic");
  s.bic = real_field(j, "bic");
  s.parameter_names = texts(j, "parameter_names");
  s.correlation = matrix_of(field(j, "correlation"), "correlation");
  return s;
}

LineFit line_fit_of(const json& j) {
  LineFit l;
  l.slope = real_field(j, "slope");
  l.intercept = real_field(j, "intercept");
  const json& covariance = field(j, "covariance");
  if (!covariance.is_null()) l.covariance = real_array<4>(covariance, "covariance");
  l.dH_min_mm = real_field(j, "dH_min_mm");
  l.dH_max_mm = real_field(j, "dH_max_mm");
  l.statistics = statistics_of(field(j, "statistics"));
  return l;
}

// A column of a table whose columns all have `rows` elements.
const json& column(const json& table, const char* name, std::size_t rows) {
  const json& c = array(field(table, name), name);
  if (c.size() != rows) damaged(std::string("column ") + name + " is not as long as the others");
  return c;
}

LoadResult load_result_of(const json& j) {
  LoadResult l;
  l.mass_kg = real_field(j, "mass_kg");
  l.pressure_Pa = real_field(j, "pressure_Pa");
  l.excluded = boolean(field(j, "excluded"), "excluded");
  l.first_line = integer_field(j, "first_line");
  const json& readings = field(j, "readings");
  const std::size_t n = array(field(readings, "time_s"), "time_s").size();
  const json &time = column(readings, "time_s", n),
             &settlement = column(readings, "settlement_mm", n),
             &line = column(readings, "line", n);
  l.readings.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    l.readings[i] = {real(time[i], "time_s"), real(settlement[i], "settlement_mm"),
                     integer(line[i], "line")};
  }
  const json& points = field(j, "points");
  const std::size_t m = array(field(points, "dH_mid_mm"), "dH_mid_mm").size();
  const json &dH = column(points, "dH_mid_mm", m), &c = column(points, "c_m_per_Pa_s", m),
             &log10_c = column(points, "log10_c", m), &interval = column(points, "interval", m),
             &right = column(points, "right", m), &left = column(points, "left", m);
  l.points.resize(m);
  for (std::size_t i = 0; i < m; ++i) {
    SoftnessPoint& p = l.points[i];
    p.dH_mid_mm = real(dH[i], "dH_mid_mm");
    p.c_m_per_Pa_s = real(c[i], "c_m_per_Pa_s");
    p.log10_c = real(log10_c[i], "log10_c");
    p.interval = integer(interval[i], "interval");
    p.right = boolean(right[i], "right");
    p.left = boolean(left[i], "left");
  }
  l.dropped = integer_field(j, "dropped");
  l.right = line_fit_of(field(j, "right"));
  l.left = line_fit_of(field(j, "left"));
  l.model_settlement_mm = real_vector(field(j, "model_settlement_mm"), "model_settlement_mm");
  l.alpha = estimate_field(j, "alpha");
  l.beta = estimate_field(j, "beta");
  l.gamma_a = estimate_field(j, "gamma_a");
  l.gamma_b = estimate_field(j, "gamma_b");
  l.dHc_mm = estimate_field(j, "dHc_mm");
  return l;
}

PressureLaw pressure_law_of(const json& j) {
  PressureLaw p;
  p.parameter = text(j, "parameter");
  p.pressure_scale_Pa = real_field(j, "pressure_scale_Pa");
  p.coefficients_P = real_array<3>(field(j, "coefficients_P"), "coefficients_P");
  p.coefficients_p = real_array<3>(field(j, "coefficients_p"), "coefficients_p");
  p.covariance_P = optional_matrix_of(field(j, "covariance_P"), "covariance_P");
  p.covariance_p = optional_matrix_of(field(j, "covariance_p"), "covariance_p");
  p.masses_kg = real_vector(field(j, "masses_kg"), "masses_kg");
  p.statistics = statistics_of(field(j, "statistics"));
  return p;
}

VehicleEstimate vehicle_estimate_of(const json& j) {
  VehicleEstimate v;
  v.pressure_Pa = real_field(j, "pressure_Pa");
  v.alpha = estimate_field(j, "alpha");
  v.beta = estimate_field(j, "beta");
  v.gamma_a = estimate_field(j, "gamma_a");
  v.gamma_b = estimate_field(j, "gamma_b");
  v.dHc_mm = estimate_field(j, "dHc_mm");
  v.covariance = optional_matrix_of(field(j, "covariance"), "covariance");
  return v;
}

MonteCarloSummary monte_carlo_of(const json& j) {
  MonteCarloSummary m;
  m.realisations = integer_field(j, "realisations");
  m.failed = integer_field(j, "failed");
  m.seed = unsigned_field(j, "seed");
  m.mean = real_array<5>(field(j, "mean"), "mean");
  m.sigma = real_array<5>(field(j, "sigma"), "sigma");
  m.sigma_robust = real_array<5>(field(j, "sigma_robust"), "sigma_robust");
  for (const json& r : array(field(j, "refits"), "refits"))
    m.refits.push_back(real_array<5>(r, "refits"));
  m.wall_s = real_field(j, "wall_s");
  return m;
}

MethodResult method_result_of(const json& j) {
  MethodResult m;
  m.name = text(j, "name");
  m.description = text(j, "description");
  m.status = text(j, "status");
  m.failure = text(j, "failure");
  for (const json& l : array(field(j, "loads"), "loads")) m.loads.push_back(load_result_of(l));
  for (const json& p : array(field(j, "plaws"), "plaws")) m.plaws.push_back(pressure_law_of(p));
  m.vehicle = vehicle_estimate_of(field(j, "vehicle"));
  m.statistics = statistics_of(field(j, "statistics"));
  const json& mc = field(j, "monte_carlo");
  if (!mc.is_null()) m.monte_carlo = monte_carlo_of(mc);
  m.wall_s = real_field(j, "wall_s");
  return m;
}

FitOptions options_of(const json& j) {
  FitOptions o;
  o.exclude_masses_kg = real_vector(field(j, "exclude_masses_kg"), "exclude_masses_kg");
  o.right_points = integer_field(j, "right_points");
  o.left_points = integer_field(j, "left_points");
  o.vehicle_pressure_Pa = real_field(j, "vehicle_pressure_Pa");
  o.monte_carlo_realisations = integer_field(j, "monte_carlo_realisations");
  o.monte_carlo_seed = unsigned_field(j, "monte_carlo_seed");
  o.methods = texts(j, "methods");
  o.global_smooth_min_width_log10c = real_field(j, "global_smooth_min_width_log10c");
  o.global_ode_rtol = real_field(j, "global_ode_rtol");
  o.stop = nullptr;
  return o;
}

TruthSummary truth_of(const json& j) {
  TruthSummary t;
  for (const json& l : array(field(j, "loads"), "loads")) {
    t.loads.push_back({real_field(l, "mass_kg"), real_field(l, "pressure_Pa"),
                       law_of(field(l, "parameters"), "parameters")});
  }
  t.vehicle = law_of(field(j, "vehicle"), "vehicle");
  t.vehicle_pressure_Pa = real_field(j, "vehicle_pressure_Pa");
  t.seed = unsigned_field(j, "seed");
  return t;
}

FitReport report_of(const json& j) {
  FitReport r;
  r.source = text(j, "source");
  r.synthetic = boolean(field(j, "synthetic"), "synthetic");
  const json& metadata = field(j, "metadata");
  if (!metadata.is_object()) damaged("metadata is not an object");
  for (auto it = metadata.begin(); it != metadata.end(); ++it) {
    if (!it->is_string()) damaged("metadata holds a non-string");
    r.metadata.emplace(it.key(), it->get<std::string>());
  }
  r.specimen_diameter_m = real_field(j, "specimen_diameter_m");
  r.specimen_height_m = real_field(j, "specimen_height_m");
  r.options = options_of(field(j, "options"));
  for (const json& m : array(field(j, "methods"), "methods"))
    r.methods.push_back(method_result_of(m));
  const json& truth = field(j, "truth");
  if (!truth.is_null()) r.truth = truth_of(truth);
  return r;
}

}  // namespace

std::string encode_report(const FitReport& r) {
  json methods = json::array();
  for (const MethodResult& m : r.methods) methods.push_back(method_result(m));
  const json j{{"format", kFormat},
               {"source", r.source},
               {"synthetic", r.synthetic},
               {"metadata", r.metadata},
               {"specimen_diameter_m", r.specimen_diameter_m},
               {"specimen_height_m", r.specimen_height_m},
               {"options", options_json(r.options)},
               {"methods", std::move(methods)},
               {"truth", r.truth ? truth_json(*r.truth) : json(nullptr)}};
  const std::vector<std::uint8_t> packed = json::to_msgpack(j);
  return std::string(packed.begin(), packed.end());
}

FitReport decode_report(std::string_view bytes) {
  json j;
  try {
    // Strict: the whole input is one value, trailing bytes are damage too.
    j = json::from_msgpack(bytes.begin(), bytes.end(), true);
  } catch (const json::exception& e) {
    damaged(std::string("not MessagePack (") + e.what() + ")");
  }
  if (text(j, "format") != kFormat) damaged("format '" + text(j, "format") + "'");
  try {
    return report_of(j);
  } catch (const json::exception& e) {
    damaged(e.what());  // not expected: every value's type is checked before it is read
  }
}

}  // namespace washboard::fit
