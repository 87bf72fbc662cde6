#include "run/sweep.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "run/worker_pool.hpp"

namespace gs {

bool isFeasible(const SolveResult& r, double tol) {
  return !r.evaluation.step.t_s.empty() && r.status != SolveStatus::Failed &&
         r.evaluation.maxViolation() <= tol;
}

/// A relative 1e-6: smaller gains are the solver's tolerance, and chasing them would only add
/// rounds.
constexpr double kMeaningfulGain = 1e-6;
bool betterSolve(const SweepPoint& a, const SweepPoint& b) {
  if (a.feasible != b.feasible) return a.feasible;
  if (!a.feasible) return false;  // two infeasible points: keep the first
  return a.result.evaluation.cost_J < b.result.evaluation.cost_J * (1 - kMeaningfulGain);
}

std::vector<double> parseColonSeparated(const std::string& text, const std::string& shown,
                                        const std::string& expected) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ':')) {
    size_t used = 0;
    double x = std::nan("");
    try {
      x = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != part.size() || part.empty() || !std::isfinite(x)) {
      throw std::invalid_argument(shown + ": '" + part + "' is not a number (expected " + expected +
                                  ")");
    }
    v.push_back(x);
  }
  return v;
}

std::vector<double> parseSpeedRange(const std::string& text) {
  const std::vector<double> v =
      parseColonSeparated(text, "--speeds '" + text + "'", "FROM:TO:STEP in m/s");
  if (v.size() != 3)
    throw std::invalid_argument("--speeds '" + text + "': expected FROM:TO:STEP in m/s");
  const double from = v[0], to = v[1], step = v[2];
  if (!(from > 0)) throw std::invalid_argument("--speeds '" + text + "': FROM must be > 0 m/s");
  if (!(to >= from)) throw std::invalid_argument("--speeds '" + text + "': TO must be >= FROM");
  if (!(step > 0)) throw std::invalid_argument("--speeds '" + text + "': STEP must be > 0");
  const double count = std::floor((to - from) / step + 1e-9) + 1;
  if (count > 1000) throw std::invalid_argument("--speeds '" + text + "': more than 1000 speeds");
  std::vector<double> speeds;
  speeds.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < static_cast<int>(count); ++i) speeds.push_back(from + i * step);
  return speeds;
}

SweepResult runSpeedSweep(const PreparedStudy& study, const SweepSettings& s,
                          const SweepProgress& progress, const std::atomic<bool>* cancel) {
  const auto start = std::chrono::steady_clock::now();
  const int K = static_cast<int>(s.speeds_mps.size());
  if (K == 0) throw std::invalid_argument("the sweep has no speeds");
  for (int i = 0; i < K; ++i) {
    if (!(s.speeds_mps[i] > 0) || !std::isfinite(s.speeds_mps[i]) ||
        (i > 0 && !(s.speeds_mps[i] > s.speeds_mps[i - 1]))) {
      throw std::invalid_argument("sweep speeds must be finite, > 0 and increasing");
    }
  }
  if (s.jobs < 1) throw std::invalid_argument("--jobs must be >= 1");
  if (s.refine_points < 1) throw std::invalid_argument("refine_points must be >= 1");
  if (!study.unsettledLimits().empty())
    throw std::invalid_argument(unsettledLimitsMessage(study.unsettledLimits()));
  const double tol = study.study().solver.feasibility_tolerance;
  std::vector<std::unique_ptr<PreparedStudy>> problems(K);
  for (int i = 0; i < K; ++i) problems[i] = study.withImposedSpeed(s.speeds_mps[i]);
  const Eigen::VectorXd P0 = study.startingPoint();

  std::mutex progress_mutex;
  auto report = [&](const SweepPoint& p, bool kept, const char* phase) {
    if (!progress) return;
    std::lock_guard<std::mutex> lock(progress_mutex);
    progress(p, kept, phase);
  };
  std::atomic<int> solves{0};
  std::atomic<long> evaluations{0};
  auto solve = [&](const PreparedStudy& prob, double speed, const Eigen::VectorXd& from, int round,
                   int warm_from, double warm_from_speed, bool phases = true) {
    SweepPoint p;
    p.speed_mps = speed;
    p.round = round;
    p.warm_from = warm_from;
    p.warm_from_speed_mps = warm_from_speed;
    SolverSettings settings = prob.study().solver;
    settings.feasibility_phases = phases;
    p.result = solveGait(prob.chain(), prob.problem(), from, settings, {}, cancel);
    p.feasible = isFeasible(p.result, tol);
    ++solves;
    evaluations += p.result.evaluations;
    return p;
  };
  auto cancelled = [&] { return cancel != nullptr && cancel->load(); };

  SweepResult out;
  out.points.resize(K);
  parallelFor(K, s.jobs, [&](int i) {
    out.points[i] =
        solve(*problems[i], s.speeds_mps[i], P0, 0, -1, std::numeric_limits<double>::quiet_NaN());
    report(out.points[i], true, "start");
  });
  std::vector<char> changed(K, 1);
  const int max_rounds = s.max_rounds > 0 ? s.max_rounds : K;
  for (int round = 1; round <= max_rounds && !cancelled(); ++round) {
    const std::vector<SweepPoint> prev = out.points;
    std::vector<char> now(K, 0);
    // One task per warm start (speed i from neighbour j whose gait changed in the last round),
    // so that both threads stay busy to the round's end; the gaits are kept in task order
    // (by speed, the slower neighbour first), so the answer does not depend on the threads.
    struct Warm {
      int i, j;
    };
    std::vector<Warm> warm;
    for (int i = 0; i < K; ++i) {
      for (int j : {i - 1, i + 1}) {
        if (j >= 0 && j < K && changed[j] && prev[j].feasible) warm.push_back({i, j});
      }
    }
    std::vector<SweepPoint> tried(warm.size());
    std::vector<char> ran(warm.size(), 0);
    parallelFor(static_cast<int>(warm.size()), s.jobs, [&](int t) {
      if (cancelled()) return;
      const auto [i, j] = warm[static_cast<size_t>(t)];
      // A speed with a feasible gait only looks for a cheaper one: no feasibility phases.
      tried[static_cast<size_t>(t)] = solve(*problems[i], s.speeds_mps[i], prev[j].result.P, round,
                                            j, s.speeds_mps[j], !prev[i].feasible);
      ran[static_cast<size_t>(t)] = 1;
    });
    for (size_t t = 0; t < warm.size(); ++t) {
      if (!ran[t]) continue;
      const int i = warm[t].i;
      SweepPoint& p = tried[t];
      const bool keep = p.result.status != SolveStatus::Cancelled && betterSolve(p, out.points[i]);
      report(p, keep, "warm");
      if (keep) {
        out.points[i] = std::move(p);
        now[i] = 1;
      }
    }
    out.rounds = round;
    changed = now;
    bool any = false;
    for (char c : now) any = any || c;
    if (!any) break;
  }

  // The largest feasible speed: k-section between the last feasible grid speed and the next.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  int last = -1;
  for (int i = 0; i < K; ++i) {
    if (out.points[i].feasible) last = i;
  }
  out.largest_feasible_speed_mps = last >= 0 ? s.speeds_mps[last] : nan;
  out.smallest_infeasible_speed_mps = last >= 0 && last + 1 < K ? s.speeds_mps[last + 1] : nan;
  if (last >= 0 && last + 1 < K && s.refine_steps > 0) {
    double lo = s.speeds_mps[last], hi = s.speeds_mps[last + 1];
    Eigen::VectorXd from = out.points[last].result.P;
    double from_speed = s.speeds_mps[last];
    const int m = s.refine_points;
    for (int step = 0; step < s.refine_steps && !cancelled(); ++step) {
      std::vector<SweepPoint> round(static_cast<size_t>(m));
      parallelFor(m, s.jobs, [&](int k) {
        const double v = lo + (hi - lo) * (k + 1) / (m + 1);
        const auto prob = study.withImposedSpeed(v);
        round[static_cast<size_t>(k)] =
            solve(*prob, v, from, out.rounds + 1 + step, -1, from_speed);
      });
      bool stop = false;
      int best = -1;  // the largest feasible speed of the round
      for (int k = 0; k < m; ++k) {
        const SweepPoint& p = round[static_cast<size_t>(k)];
        report(p, true, "refine");
        if (p.result.status == SolveStatus::Cancelled) stop = true;
        if (p.feasible) best = k;
      }
      if (stop) break;
      // The bracket: above the largest feasible speed, the next speed solved (infeasible, or hi).
      const int above = best + 1;
      const double next_hi = above < m ? round[static_cast<size_t>(above)].speed_mps : hi;
      if (best >= 0) {
        lo = round[static_cast<size_t>(best)].speed_mps;
        from = round[static_cast<size_t>(best)].result.P;
        from_speed = lo;
      }
      hi = next_hi;
      for (SweepPoint& p : round) out.refinement.push_back(std::move(p));
    }
    out.largest_feasible_speed_mps = lo;
    out.smallest_infeasible_speed_mps = hi;
  }
  out.cancelled = cancelled();
  out.solves = solves;
  out.evaluations = evaluations;
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace gs
