#include "sim/detail/maccormack_batch.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace washboard::sim::detail {

namespace {

bool same_grid(const Model& a, const Model& b) {
  const Softness &s = a.softness, &t = b.softness;
  return a.cells == b.cells && a.dx == b.dx && a.time_unit_s == b.time_unit_s &&
         a.height_unit_m == b.height_unit_m && a.H0 == b.H0 &&
         a.softness_shift == b.softness_shift && s.a_cross == t.a_cross && s.slope_a == t.slope_a &&
         s.offset_a == t.offset_a && s.slope_b == t.slope_b && s.offset_b == t.offset_b;
}

}  // namespace

std::vector<CaseResult> run_maccormack_batch(const Vehicle& vehicle, const Road& road,
                                             const SoftnessLaw& law, const SolverOptions& options,
                                             const std::vector<Case>& cases, std::size_t& failed,
                                             const RunControl& control) {
  const auto start = std::chrono::steady_clock::now();
  const int m = static_cast<int>(cases.size());
  if (m < 1 || m > kMaxBatch) throw std::logic_error("maccormack batch: 1 to 8 cases");
  if (vehicle.contact == Contact::kUnilateral) {
    throw std::logic_error("maccormack batch: bilateral contact only (unilateral runs run_case)");
  }
  std::vector<Model> models;
  std::vector<Recorder> recorders;
  models.reserve(m);  // the recorders keep references to the models
  recorders.reserve(m);
  for (const Case& c : cases) {
    models.push_back(make_model(vehicle, road, law, options, c));
    recorders.emplace_back(models.back(), options, c);
    if (!same_grid(models.front(), models.back()) ||
        recorders.back().event_times() != recorders.front().event_times()) {
      throw std::logic_error("maccormack batch: the cases do not share a grid");
    }
  }
  const Model& model = models.front();
  const int n = model.cells;
  const int w = m <= 4 ? 4 : 8;
  const std::size_t size = static_cast<std::size_t>(n + 2) * w;
  std::vector<double> H(size), Z(size), Y(size), Hs(size), Zs(size), Ys(size), shift(n + 2);
  for (int j = 0; j < n; ++j) {
    for (int c = 0; c < w; ++c) H[(j + 1) * w + c] = Z[(j + 1) * w + c] = model.H0[j];
    shift[j + 1] = model.softness_shift[j];
  }
  const MacCormackBatchArrays arrays{n,         w,         H.data(),  Z.data(),    Y.data(),
                                     Hs.data(), Zs.data(), Ys.data(), shift.data()};
  const MacCormackBatchKernel kernel = maccormack_batch_kernel();

  // One cell's profiles, contiguous, for the recorder and the blow-up check.
  std::vector<double> h(n), z(n), y(n);
  auto gather = [&](int c, bool all) {
    for (int j = 0; j < n; ++j) {
      h[j] = H[(j + 1) * w + c];
      if (all) z[j] = Z[(j + 1) * w + c], y[j] = Y[(j + 1) * w + c];
    }
  };
  for (int c = 0; c < m; ++c) {
    gather(c, true);
    recorders[c].record_initial(h.data(), z.data());
  }

  // As in run_maccormack, and per cell on the same schedule, so that each recorder sees the
  // states a single run shows it, and a blow-up is reported at the same step.
  const long long kCheckEvery = std::clamp<long long>(kCellUpdatesPerCheck / n, 1, 1024);
  constexpr long long kWatchEvery = 64;
  const double dt_max = model.dt_max;
  explicit_steps_within_budget("maccormack", recorders.front().event_times(), model, control);
  double t = 0;
  long long steps = 0;
  std::vector<long long> next(m);
  const std::vector<double>& events = recorders.front().event_times();
  for (std::size_t e = 0; e < events.size(); ++e) {
    const double span = events[e] - t;
    const long long count = std::max(1LL, static_cast<long long>(std::ceil(span / dt_max)));
    const double dt = span / count;
    MacCormackBatchConstants k;
    k.dt = dt;
    k.r = dt / model.dx;
    k.softness = model.softness;
    for (int c = 0; c < w; ++c) {
      const double gamma = models[c < m ? c : 0].gamma;
      k.two_gamma[c] = 2.0 * gamma;
      k.two_gamma_r[c] = 2.0 * gamma * dt / model.dx;
    }
    auto schedule = [&](int c, long long done) {
      next[c] = done + std::min(recorders[c].watching() ? kWatchEvery : kCheckEvery, count - done);
    };
    for (int c = 0; c < m; ++c) schedule(c, 0);
    for (long long done = 0; done < count;) {
      const long long to = *std::min_element(next.begin(), next.end());
      kernel(arrays, k, to - done);
      steps += to - done;
      done = to;
      const double now = t + done * dt;
      check_stop(control, "maccormack", now, model);
      for (int c = 0; c < m; ++c) {
        if (next[c] != done) continue;
        gather(c, true);
        const double worst = std::max({max_abs_or_inf(h.data(), n), max_abs_or_inf(z.data(), n),
                                       max_abs_or_inf(y.data(), n)});
        if (!(worst <= kAbsurd)) {
          failed = static_cast<std::size_t>(c);
          throw_unstable(
              "maccormack", now, steps, models[c],
              std::isfinite(worst) ? "values beyond 1e6 vertical units" : "non-finite values");
        }
        if (done < count) recorders[c].watch(now, h.data());
        schedule(c, done);
      }
    }
    t = events[e];
    for (int c = 0; c < m; ++c) {
      gather(c, true);
      recorders[c].record(e, h.data(), z.data());
    }
  }

  // The batch's time shared out: each cell's cost, as a single run's wall_s is.
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / m;
  std::vector<CaseResult> results;
  results.reserve(m);
  for (int c = 0; c < m; ++c) {
    RunStats stats;
    stats.steps = steps;
    stats.cell_updates = steps * n;
    stats.wall_s = wall_s;
    results.push_back(finish_case(recorders[c], stats, options.phase_rule));
  }
  return results;
}

}  // namespace washboard::sim::detail
