#include "run/design_map.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "io/study.hpp"
#include "run/result.hpp"
#include "run/worker_pool.hpp"

namespace gs {

using json = nlohmann::json;

namespace {

constexpr const char* kJointFields[] = {"lower_rad",
                                        "upper_rad",
                                        "velocity_radps",
                                        "effort_Nm",
                                        "stall_torque_Nm",
                                        "no_load_speed_radps",
                                        "gear_ratio",
                                        "torque_constant_NmpA",
                                        "winding_resistance_ohm"};

bool isJointField(const std::string& f) {
  return std::find(std::begin(kJointFields), std::end(kJointFields), f) != std::end(kJointFields);
}

std::vector<std::string> split(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream in(key);
  std::string part;
  while (std::getline(in, part, '.')) parts.push_back(part);
  return parts;
}

/// A number as typed: 12 significant digits (0.3, not 0.29999999999999999).
std::string shown(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", x);
  return buf;
}

/// The study file's fields that are not design settings: the format's own.
bool notASetting(const std::string& key) {
  return key == "version" || key == "format";
}

void numericLeaves(const json& j, const std::string& prefix, std::vector<std::string>& out) {
  for (const auto& [k, v] : j.items()) {
    const std::string key = prefix.empty() ? k : prefix + "." + k;
    if (v.is_object()) {
      if (key != "joints") numericLeaves(v, key, out);
    } else if ((v.is_number() || (key == "speed.imposed_mps" && v.is_null())) &&
               !notASetting(key)) {
      out.push_back(key);
    }
  }
}

/// The settings of a point, as --vary words: "contact.sole_length_m=0.16 joints.*.velocity_radps=4".
std::string settingsOf(const std::vector<MapAxis>& axes, const std::vector<double>& values) {
  std::string w;
  for (size_t a = 0; a < axes.size(); ++a)
    w += (a ? " " : "") + axes[a].key + "=" + shown(values[a]);
  return w;
}

/// Two keys that set the same field: equal, or a joint's limit and every joint's.
bool overlap(const std::string& a, const std::string& b) {
  if (a == b) return true;
  const std::vector<std::string> pa = split(a), pb = split(b);
  return pa.size() == 3 && pb.size() == 3 && pa[0] == "joints" && pb[0] == "joints" &&
         pa[2] == pb[2] && (pa[1] == "*" || pb[1] == "*");
}

constexpr size_t kMaxMapPoints = 10000;

}  // namespace

std::vector<int> mapNeighbours(int n0, int n1, int k) {
  std::vector<int> nb;
  const int i0 = k % n0, i1 = k / n0;
  if (i1 > 0) nb.push_back(k - n0);
  if (i0 > 0) nb.push_back(k - 1);
  if (i0 + 1 < n0) nb.push_back(k + 1);
  if (i1 + 1 < n1) nb.push_back(k + n0);
  return nb;  // increasing
}

std::pair<int, int> shardPoints(int points, const MapShard& shard) {
  const std::string where =
      "--shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count);
  if (shard.count < 1) throw std::invalid_argument(where + ": N must be at least 1");
  if (shard.index < 0 || shard.index >= shard.count)
    throw std::invalid_argument(where + ": K must be 0 to " + std::to_string(shard.count - 1) +
                                " (shards are numbered from 0)");
  if (shard.count > points)
    throw std::invalid_argument(where + ": the map has " + std::to_string(points) + " point" +
                                (points == 1 ? "" : "s") + ", so at most " +
                                std::to_string(points) + " shard" + (points == 1 ? "" : "s"));
  const auto at = [&](int k) {
    return static_cast<int>(static_cast<long long>(k) * points / shard.count);
  };
  return {at(shard.index), at(shard.index + 1)};
}

MapShard parseMapShard(const std::string& text) {
  const auto bad = [&](const std::string& what) {
    return std::invalid_argument("--shard '" + text + "': " + what);
  };
  const auto slash = text.find('/');
  const auto number = [&](const std::string& part) {
    if (part.empty() || part.size() > 6 ||
        part.find_first_not_of("0123456789") != std::string::npos)
      throw bad("expected K/N, shard K (numbered from 0) of N, e.g. 0/4");
    return std::stoi(part);
  };
  if (slash == std::string::npos)
    throw bad("expected K/N, shard K (numbered from 0) of N, e.g. 0/4");
  MapShard s;
  s.index = number(text.substr(0, slash));
  s.count = number(text.substr(slash + 1));
  if (s.count < 1) throw bad("N must be at least 1");
  if (s.index >= s.count)
    throw bad("K must be 0 to " + std::to_string(s.count - 1) + " (shards are numbered from 0)");
  return s;
}

MapAxis parseMapAxis(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument("--vary '" + text + "': expected KEY=FROM:TO:STEP or KEY=VALUE");
  MapAxis axis;
  axis.key = text.substr(0, eq);
  const std::string range = text.substr(eq + 1);
  const std::vector<double> v =
      parseColonSeparated(range, "--vary '" + text + "'", "KEY=FROM:TO:STEP");
  if (v.size() == 1) {
    axis.values = v;
    return axis;
  }
  if (v.size() != 3)
    throw std::invalid_argument("--vary '" + text + "': expected KEY=FROM:TO:STEP or KEY=VALUE");
  const double from = v[0], to = v[1], step = v[2];
  if (!(to >= from)) throw std::invalid_argument("--vary '" + text + "': TO must be >= FROM");
  if (!(step > 0)) throw std::invalid_argument("--vary '" + text + "': STEP must be > 0");
  const double count = std::floor((to - from) / step + 1e-9) + 1;
  if (count > 1000) throw std::invalid_argument("--vary '" + text + "': more than 1000 values");
  for (int i = 0; i < static_cast<int>(count); ++i) axis.values.push_back(from + i * step);
  return axis;
}

Study studyWithSetting(const Study& study, const StanceChain& chain, const std::string& key,
                       double value) {
  const std::string where = key + "=" + shown(value);
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument("--vary " + where + ": " + what);
  };
  if (!std::isfinite(value)) fail("not a finite number");
  json j = json::parse(studyToJson(study));
  const std::vector<std::string> parts = split(key);
  if (parts.size() == 3 && parts[0] == "joints") {
    if (!isJointField(parts[2]))
      fail("'" + parts[2] +
           "' is not a joint setting (expected lower_rad, upper_rad, velocity_radps, effort_Nm, "
           "stall_torque_Nm, no_load_speed_radps, gear_ratio, torque_constant_NmpA or "
           "winding_resistance_ohm)");
    std::vector<std::string> names;
    if (parts[1] == "*") {
      for (const ChainJoint& cj : chain.joints()) names.push_back(cj.name);
    } else {
      bool known = false;
      for (const ChainJoint& cj : chain.joints()) known = known || cj.name == parts[1];
      if (!known) fail("no joint '" + parts[1] + "' on the sole-to-sole chain");
      names.push_back(parts[1]);
    }
    for (const std::string& n : names) j["joints"][n][parts[2]] = value;
  } else {
    json* node = &j;
    for (size_t i = 0; i < parts.size(); ++i) {
      if (!node->is_object() || !node->contains(parts[i]))
        fail("not a setting of the study (gaitstudio-cli map --list-keys names them)");
      node = &(*node)[parts[i]];
    }
    if (notASetting(key) || !(node->is_number() || (key == "speed.imposed_mps" && node->is_null())))
      fail("not a numeric setting of the study (gaitstudio-cli map --list-keys names them)");
    if (node->is_number_integer()) {
      if (value != std::floor(value) || std::abs(value) > 1e15) fail("expected an integer");
      *node = static_cast<long long>(value);
    } else {
      *node = value;
    }
  }
  // Checked as a study file is; the package paths given on the command line (recorded,
  // absolute, in the study) are kept.
  Study s = parseStudy(j.dump(), "--vary " + where);
  s.package_paths = study.package_paths;
  return s;
}

std::vector<std::string> mapKeys(const PreparedStudy& prepared) {
  std::vector<std::string> keys;
  numericLeaves(json::parse(studyToJson(prepared.study())), "", keys);
  // The actuator's settings where the study has them (one alone is refused: the envelope
  // needs both of its numbers, the motor both of its constants).
  const JointLimitSet& lim = prepared.limits();
  auto has = [&](int i, const std::string& f) {
    if (f == "stall_torque_Nm" || f == "no_load_speed_radps") return lim.stall_torque_Nm[i] > 0;
    if (f == "gear_ratio" || f == "torque_constant_NmpA" || f == "winding_resistance_ohm")
      return lim.torque_constant_NmpA[i] > 0;
    return true;
  };
  for (const char* f : kJointFields) {
    bool all = true;
    for (int i = 0; i < kChainJoints; ++i) all = all && has(i, f);
    if (all) keys.push_back(std::string("joints.*.") + f);
  }
  // One joint's limits; not one joint's actuator (both legs need the same: Study::limits).
  const auto& joints = prepared.chain().joints();
  for (int i = 0; i < kChainJoints; ++i)
    for (const char* f : {"lower_rad", "upper_rad", "velocity_radps", "effort_Nm"})
      keys.push_back("joints." + joints[static_cast<size_t>(i)].name + "." + f);
  return keys;
}

void checkMapSettings(const PreparedStudy& base, const MapSettings& s) {
  const int A = static_cast<int>(s.axes.size());
  if (A < 1 || A > 2) throw std::invalid_argument("a map varies one or two settings (--vary)");
  if (s.jobs < 1) throw std::invalid_argument("--jobs must be >= 1");
  for (int a = 0; a < A; ++a) {
    if (s.axes[a].values.empty())
      throw std::invalid_argument("--vary " + s.axes[a].key + ": no values");
    for (size_t k = 1; k < s.axes[a].values.size(); ++k)
      if (!(s.axes[a].values[k] > s.axes[a].values[k - 1]))
        throw std::invalid_argument("--vary " + s.axes[a].key + ": values must increase");
    // The key is checked once, at the first value; a value refused elsewhere is that
    // point's error.
    (void)studyWithSetting(base.study(), base.chain(), s.axes[a].key, s.axes[a].values[0]);
    if (s.max_speed && s.axes[a].key == "speed.imposed_mps")
      throw std::invalid_argument(
          "--max-speed with speed.imposed_mps varied: the largest speed is found by imposing "
          "speeds, so the speed cannot also be an axis");
  }
  if (A == 2 && overlap(s.axes[0].key, s.axes[1].key))
    throw std::invalid_argument(
        s.axes[0].key == s.axes[1].key
            ? "--vary " + s.axes[0].key + " is given twice"
            : "--vary " + s.axes[0].key + " and --vary " + s.axes[1].key +
                  " set the same limit (the second would overwrite the first)");
  size_t points = 1;
  for (const MapAxis& a : s.axes) points *= a.values.size();
  if (points > kMaxMapPoints)
    throw std::invalid_argument("the map has " + std::to_string(points) + " points; at most " +
                                std::to_string(kMaxMapPoints));
  if (s.shard) (void)shardPoints(static_cast<int>(points), *s.shard);
  if (s.max_speed) {
    if (s.speed_sweep.speeds_mps.empty())
      throw std::invalid_argument("--max-speed: the speed sweep has no speeds");
    if (s.speed_sweep.refine_points < 1)
      throw std::invalid_argument("--max-speed: refine_points must be >= 1");
  }
  if (!base.unsettledLimits().empty())
    throw std::invalid_argument(unsettledLimitsMessage(base.unsettledLimits()));
}

MapResult runDesignMap(const PreparedStudy& base, const MapSettings& s, const MapProgress& progress,
                       const std::atomic<bool>* cancel) {
  const auto start = std::chrono::steady_clock::now();
  checkMapSettings(base, s);
  const int A = static_cast<int>(s.axes.size());

  MapResult out;
  out.axes = s.axes;
  if (s.max_speed) out.speed_sweep = s.speed_sweep;
  out.max_rounds = s.max_rounds;
  const int n0 = static_cast<int>(s.axes[0].values.size());
  const int n1 = A == 2 ? static_cast<int>(s.axes[1].values.size()) : 1;
  const int G = n0 * n1;  // the grid's points
  // The slice solved: grid points [B, B + K); the whole grid without a shard. Below, k is an
  // index into the slice's points, B + k the point's grid index.
  const std::pair<int, int> slice = s.shard ? shardPoints(G, *s.shard) : std::pair<int, int>{0, G};
  const int B = slice.first, E = slice.second;
  const int K = E - B;
  out.shard = s.shard;
  out.first_point = B;
  out.points.resize(static_cast<size_t>(K));
  out.prepared.resize(static_cast<size_t>(K));
  for (int t = 0; t < K; ++t) {
    MapPoint& p = out.points[static_cast<size_t>(t)];
    const int k = B + t;
    p.index = {k % n0};
    p.values = {s.axes[0].values[static_cast<size_t>(k % n0)]};
    if (A == 2) {
      p.index.push_back(k / n0);
      p.values.push_back(s.axes[1].values[static_cast<size_t>(k / n0)]);
    }
  }
  auto cancelled = [&] { return cancel != nullptr && cancel->load(); };
  std::mutex progress_mutex;
  auto report = [&](const MapPoint& p, bool kept, const char* phase) {
    if (!progress) return;
    // The point's index in the slice (its grid index less the slice's first).
    const size_t k = static_cast<size_t>(p.index[0] + (A == 2 ? p.index[1] * n0 : 0) - B);
    std::lock_guard<std::mutex> lock(progress_mutex);
    progress(p, kept, phase, out.prepared[k].get());
  };
  std::atomic<int> solves{0};
  std::atomic<long> evaluations{0};
  auto solve = [&](const PreparedStudy& prob, const Eigen::VectorXd& from, int round, int warm_from,
                   bool phases) {
    SweepPoint sp;
    sp.speed_mps = prob.study().problem.imposed_speed_mps;
    sp.round = round;
    sp.warm_from = warm_from;
    SolverSettings settings = prob.study().solver;
    settings.feasibility_phases = phases;
    sp.result = solveGait(prob.chain(), prob.problem(), from, settings, {}, cancel);
    sp.feasible = isFeasible(sp.result, prob.study().solver.feasibility_tolerance);
    ++solves;
    evaluations += sp.result.evaluations;
    return sp;
  };

  // Round 0: every point's study, posed and solved from its own start.
  parallelFor(K, s.jobs, [&](int k) {
    MapPoint& p = out.points[static_cast<size_t>(k)];
    if (cancelled()) {
      p.error = "the map was cancelled before this point was solved";
      return;
    }
    Eigen::VectorXd from;
    try {
      Study st = base.study();
      for (int a = 0; a < A; ++a)
        st = studyWithSetting(st, base.chain(), s.axes[a].key, p.values[static_cast<size_t>(a)]);
      auto prepared = base.withStudy(st);
      // The study's initial guess, unless the map changed the parameter count
      // (timing.segments): then the default start of that point's problem.
      const bool guess_fits = !st.initial_guess || static_cast<int>(st.initial_guess->size()) ==
                                                       prepared->parameterCount();
      from = guess_fits ? prepared->startingPoint()
                        : defaultInitialGuess(prepared->chain(), prepared->problem());
      out.prepared[static_cast<size_t>(k)] = std::move(prepared);
    } catch (const std::exception& e) {
      const std::string what = e.what();
      p.error =
          what.rfind("--vary", 0) == 0 ? what : "at " + settingsOf(s.axes, p.values) + ": " + what;
      report(p, false, "not posed");
      return;
    }
    const PreparedStudy& prob = *out.prepared[static_cast<size_t>(k)];
    p.solve = solve(prob, from, 0, -1, true);
    report(p, true, "start");
  });

  // Warm starts from the grid neighbours in the slice, round by round (slice indices).
  auto neighbours = [&](int t) {
    std::vector<int> nb;
    for (int j : mapNeighbours(n0, n1, B + t))
      if (j >= B && j < E) nb.push_back(j - B);
    return nb;
  };
  std::vector<char> changed(static_cast<size_t>(K), 1);
  const int max_rounds = s.max_rounds > 0 ? s.max_rounds : G;
  for (int round = 1; round <= max_rounds && !cancelled(); ++round) {
    std::vector<SweepPoint> prev(static_cast<size_t>(K));
    for (int k = 0; k < K; ++k)
      prev[static_cast<size_t>(k)] = out.points[static_cast<size_t>(k)].solve;
    struct Warm {
      int i, j;
    };
    std::vector<Warm> warm;
    for (int i = 0; i < K; ++i) {
      if (!out.prepared[static_cast<size_t>(i)]) continue;
      for (int j : neighbours(i)) {
        const SweepPoint& from = prev[static_cast<size_t>(j)];
        if (changed[static_cast<size_t>(j)] && from.feasible &&
            from.result.P.size() == out.prepared[static_cast<size_t>(i)]->parameterCount())
          warm.push_back({i, j});
      }
    }
    std::vector<SweepPoint> tried(warm.size());
    std::vector<char> ran(warm.size(), 0);
    parallelFor(static_cast<int>(warm.size()), s.jobs, [&](int t) {
      if (cancelled()) return;
      const auto [i, j] = warm[static_cast<size_t>(t)];
      // A point with a feasible gait only looks for a cheaper one: no feasibility phases.
      tried[static_cast<size_t>(t)] =
          solve(*out.prepared[static_cast<size_t>(i)], prev[static_cast<size_t>(j)].result.P, round,
                B + j, !prev[static_cast<size_t>(i)].feasible);
      ran[static_cast<size_t>(t)] = 1;
    });
    std::vector<char> now(static_cast<size_t>(K), 0);
    for (size_t t = 0; t < warm.size(); ++t) {
      if (!ran[t]) continue;
      MapPoint& p = out.points[static_cast<size_t>(warm[t].i)];
      const bool keep =
          tried[t].result.status != SolveStatus::Cancelled && betterSolve(tried[t], p.solve);
      if (keep) {
        p.solve = std::move(tried[t]);
        now[static_cast<size_t>(warm[t].i)] = 1;
      }
      if (progress) {  // a discarded solve is shown as this point's, without keeping it
        MapPoint shown_point = p;
        if (!keep) shown_point.solve = tried[t];
        report(shown_point, keep, "warm");
      }
    }
    out.rounds = round;
    changed = now;
    if (std::none_of(now.begin(), now.end(), [](char c) { return c != 0; })) break;
  }

  // The largest feasible imposed speed at each design: a speed sweep per point.
  if (s.max_speed && !cancelled()) {
    SweepSettings ss = s.speed_sweep;
    ss.jobs = 1;
    parallelFor(K, s.jobs, [&](int k) {
      if (cancelled() || !out.prepared[static_cast<size_t>(k)]) return;
      MapPoint& p = out.points[static_cast<size_t>(k)];
      SweepResult sw;
      try {
        // The sweep starts from the point's study start; a guess that does not fit this
        // point's parameter count (timing.segments varied) gives way to the default start.
        const PreparedStudy& prob = *out.prepared[static_cast<size_t>(k)];
        if (prob.study().initial_guess &&
            static_cast<int>(prob.study().initial_guess->size()) != prob.parameterCount()) {
          Study st = prob.study();
          st.initial_guess.reset();
          sw = runSpeedSweep(*prob.withStudy(st), ss, {}, cancel);
        } else {
          sw = runSpeedSweep(prob, ss, {}, cancel);
        }
      } catch (const std::exception& e) {
        p.max_speed_error = e.what();
        report(p, false, "max-speed");
        return;
      }
      p.largest_feasible_speed_mps = sw.largest_feasible_speed_mps;
      p.smallest_infeasible_speed_mps = sw.smallest_infeasible_speed_mps;
      p.speed_sweep_solves = sw.solves;
      solves += sw.solves;
      evaluations += sw.evaluations;
      report(p, true, "max-speed");
    });
  }
  out.cancelled = cancelled();
  out.solves = solves;
  out.evaluations = evaluations;
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

std::optional<MapPointFigures> mapPointFigures(const PreparedStudy& prep, const MapPoint& p) {
  const GaitEvaluation& ev = p.solve.result.evaluation;
  if (!p.error.empty() || ev.step.t_s.empty()) return std::nullopt;
  MapPointFigures f;
  f.summary = summarizeResult(prep, ev);
  const JointLimitSet& lim = prep.limits();
  for (int j = 0; j < kChainJoints; ++j) {
    double tau = 0, rate = 0;
    for (const Vector12d& t : ev.torque_Nm) tau = std::max(tau, std::abs(t[j]));
    for (const Vector12d& qd : ev.step.qd_radps) rate = std::max(rate, std::abs(qd[j]));
    f.torque_fraction.push_back(tau / lim.effort_Nm[j]);
    f.rate_fraction.push_back(rate / lim.velocity_radps[j]);
    f.max_torque_fraction = std::max(f.max_torque_fraction, f.torque_fraction.back());
  }
  return f;
}

std::vector<std::pair<std::string, std::string>> mapFiles(const PreparedStudy& base,
                                                          const MapResult& map,
                                                          const std::string& study_path, int jobs,
                                                          bool point_results) {
  const size_t K = map.points.size();
  struct Figures {
    std::string result_file, result_text;
    std::string solution;  // the result file's solution block; empty without a gait
    ResultSummary summary;
    std::vector<double> torque_fraction, rate_fraction;  // per joint, max |Γ| / effort, …
    std::vector<std::string> families;                   // binding or violated, by severity
  };
  std::vector<Figures> fig(K);
  parallelFor(static_cast<int>(K), std::max(1, jobs), [&](int k) {
    const MapPoint& p = map.points[static_cast<size_t>(k)];
    const auto& prep = map.prepared[static_cast<size_t>(k)];
    const GaitEvaluation& ev = p.solve.result.evaluation;
    if (!prep || ev.step.t_s.empty()) return;
    Figures& f = fig[static_cast<size_t>(k)];
    std::optional<MapPointFigures> figures = mapPointFigures(*prep, p);
    if (!figures) return;  // a point with an error has no figures (a map read back)
    MapPointFigures& pf = *figures;
    f.summary = pf.summary;
    f.torque_fraction = std::move(pf.torque_fraction);
    f.rate_fraction = std::move(pf.rate_fraction);
    f.solution = resultSolutionJson(*prep, p.solve.result);
    // The families, from the block's limits (limitsOfSolve's groups, by severity): its
    // multipliers are a least-squares fit, not worth a second time.
    // Parsed into a named value: a range-for over a member of json::parse's temporary reads
    // freed memory (the temporary dies before the loop; C++20 extends only the outer value).
    const json block = json::parse(f.solution);
    std::set<std::string> seen;
    for (const json& g : block.at("limits")) {
      const std::string family = g["family"].get<std::string>();
      if (seen.insert(family).second) f.families.push_back(family);
    }
    if (point_results) {
      f.result_file = "result-" + std::to_string(map.first_point + k) + ".json";
      f.result_text = resultToJson(*prep, p.solve.result);
    }
  });

  const auto& joints = base.chain().joints();
  std::ostringstream csv;
  for (const MapAxis& a : map.axes) csv << a.key << ',';
  csv << "status,feasible,cost_J_N2ms,half_step_length_m,speed_mps,max_constraint_violation,"
         "min_cop_margin_m,impulse_z_N_s,positive_work_per_m_J_per_m,"
         "electrical_energy_per_m_J_per_m,cost_of_transport,peak_electrical_power_W";
  for (const ChainJoint& cj : joints) csv << ",max_torque_fraction_" << cj.name;
  for (const ChainJoint& cj : joints) csv << ",max_rate_fraction_" << cj.name;
  csv << ",limiting_families,largest_feasible_speed_mps,round,warm_from_point,iterations,"
         "evaluations,wall_time_s,error,result_file\n";
  json points = json::array();
  std::vector<std::pair<std::string, std::string>> files;
  for (size_t k = 0; k < K; ++k) {
    const MapPoint& p = map.points[k];
    Figures& f = fig[k];
    const SolveResult& r = p.solve.result;
    const bool have = !f.solution.empty();
    for (double v : p.values) csv << csvNumber(v, 12) << ',';
    const std::string status = !p.error.empty() ? "not posed" : toString(r.status);
    csv << status << ',' << (p.solve.feasible ? "true" : "false") << ',';
    if (have) {
      const GaitEvaluation& ev = r.evaluation;
      const double Ts = map.prepared[k]->study().problem.timing.step_duration_s;
      csv << csvNumber(ev.cost_J) << ',' << csvNumber(ev.step.half_step_length_m) << ','
          << csvNumber(ev.step.half_step_length_m / Ts) << ',' << csvNumber(ev.maxViolation())
          << ',' << csvNumber(f.summary.min_cop_margin_m) << ','
          << csvNumber(f.summary.impulse_z_N_s) << ','
          << csvNumber(f.summary.energy.positive_work_per_m_J_per_m) << ','
          << csvNumber(f.summary.energy.electrical_energy_per_m_J_per_m) << ','
          << csvNumber(f.summary.energy.cost_of_transport) << ','
          << csvNumber(f.summary.energy.peak_electrical_power_W);
      for (double x : f.torque_fraction) csv << ',' << csvNumber(x, 6);
      for (double x : f.rate_fraction) csv << ',' << csvNumber(x, 6);
    } else {
      csv << ",,,,,,,,,";
      for (size_t j = 0; j < 2 * joints.size(); ++j) csv << ',';
    }
    std::string families;
    for (const std::string& fam : f.families) families += (families.empty() ? "" : ";") + fam;
    csv << ',' << families << ',' << csvNumber(p.largest_feasible_speed_mps, 12) << ','
        << p.solve.round << ',' << (p.solve.warm_from >= 0 ? std::to_string(p.solve.warm_from) : "")
        << ',' << r.iterations << ',' << r.evaluations << ',' << csvNumber(r.wall_time_s) << ',';
    // The error in one field: quoted, its quotes doubled.
    if (!p.error.empty() || !p.max_speed_error.empty()) {
      std::string e = !p.error.empty() ? p.error : "max speed: " + p.max_speed_error;
      for (size_t at = e.find('"'); at != std::string::npos; at = e.find('"', at + 2))
        e.insert(at, 1, '"');
      csv << '"' << e << '"';
    }
    csv << ',' << f.result_file << '\n';

    json jp = {
        {"index", p.index},
        {"values", p.values},
        {"status", status},
        {"feasible", p.solve.feasible},
        {"round", p.solve.round},
        {"warm_from_point", p.solve.warm_from >= 0 ? json(p.solve.warm_from) : json(nullptr)},
        {"limiting_families", f.families},
        {"result_file", f.result_file}};
    if (!p.error.empty()) jp["error"] = p.error;
    if (!p.max_speed_error.empty()) jp["max_speed_error"] = p.max_speed_error;
    if (have) {
      jp["solution"] = json::parse(f.solution);
      jp["summary"] = {{"min_cop_margin_m", f.summary.min_cop_margin_m},
                       {"impulse_z_N_s", f.summary.impulse_z_N_s},
                       {"max_abs_torque_Nm", f.summary.max_abs_torque_Nm},
                       {"max_abs_joint_rate_radps", f.summary.max_abs_joint_rate_radps},
                       {"energy", energyJson(f.summary.energy)}};
      json per_joint = json::object();
      for (size_t j = 0; j < joints.size(); ++j)
        per_joint[joints[j].name] = {{"max_torque_fraction", f.torque_fraction[j]},
                                     {"max_rate_fraction", f.rate_fraction[j]}};
      jp["joints"] = per_joint;
    }
    auto numOrNull = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
    if (std::isfinite(p.largest_feasible_speed_mps) || p.speed_sweep_solves > 0) {
      jp["largest_feasible_speed_mps"] = numOrNull(p.largest_feasible_speed_mps);
      jp["smallest_infeasible_speed_mps"] = numOrNull(p.smallest_infeasible_speed_mps);
      jp["speed_sweep_solves"] = p.speed_sweep_solves;
    }
    points.push_back(std::move(jp));
    if (!f.result_file.empty()) files.push_back({f.result_file, f.result_text});
  }
  json axes = json::array();
  for (const MapAxis& a : map.axes) axes.push_back({{"key", a.key}, {"values", a.values}});
  json j;
  j["format"] = "gaitstudio.map";
  j["version"] = 1;
  std::error_code ec;
  j["study"] = std::filesystem::absolute(study_path, ec).lexically_normal().string();
  j["base_study"] = json::parse(studyToJson(base.study()));
  j["joints"] = json::array();
  for (const ChainJoint& cj : joints) j["joints"].push_back(cj.name);
  j["axes"] = axes;
  if (map.speed_sweep) {
    j["max_speed"] = {{"speeds_mps", map.speed_sweep->speeds_mps},
                      {"refine_steps", map.speed_sweep->refine_steps},
                      {"refine_points", map.speed_sweep->refine_points}};
  }
  j["points"] = points;
  j["rounds"] = map.rounds;
  j["solves"] = map.solves;
  j["evaluations"] = map.evaluations;
  j["jobs"] = jobs;
  j["wall_time_s"] = map.wall_time_s;
  j["cancelled"] = map.cancelled;
  if (map.shard) {  // a part of a map (run/map_shard.hpp merges them)
    std::vector<int> held(K);
    for (size_t k = 0; k < K; ++k) held[k] = map.first_point + static_cast<int>(k);
    size_t grid_points = 1;
    for (const MapAxis& a : map.axes) grid_points *= a.values.size();
    j["shard"] = {{"index", map.shard->index},
                  {"count", map.shard->count},
                  {"points", held},
                  {"grid_points", grid_points},
                  {"max_rounds", map.max_rounds}};
  }
  files.push_back({"map.csv", csv.str()});
  // Names from the URDF need not be UTF-8: replaced, as in result files, rather than refused.
  files.push_back({"map.json", j.dump(1, ' ', false, json::error_handler_t::replace) + "\n"});
  return files;
}

}  // namespace gs
