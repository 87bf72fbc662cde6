#pragma once
// The paper's Fig. 8 study: the optimal J against an imposed speed v = d / T_s, over a grid
// of speeds, solved on several threads, each speed warm-started from its neighbours, and
// the largest feasible speed found by bisection past the grid's last feasible speed.
//
// The schedule is deterministic whatever the thread count: round 0 solves every speed from
// the study's starting point; each later round re-solves speed i from the round-before
// solution of each neighbour (i − 1, i + 1) that changed in that round, and keeps a result
// only if it is better (feasible where the current one is not, or feasible with a J lower by
// more than a relative 1e-6).
// Rounds stop when nothing changes (or after `max_rounds`). Every solve reads only the
// previous round's results, so --jobs changes the wall time, never the answer.

#include <atomic>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "run/prepared_study.hpp"

namespace gs {

struct SweepSettings {
  std::vector<double> speeds_mps;  ///< the grid, increasing, each > 0
  int jobs = 1;                    ///< worker threads (≥ 1)
  int max_rounds = 0;              ///< warm-start rounds after round 0; 0: as many as speeds
  int refine_steps = 6;            ///< bisection steps past the last feasible grid speed; 0: none
};

struct SweepPoint {
  double speed_mps = 0.0;
  int round = 0;  ///< the round that produced the kept result
  int warm_from =
      -1;  ///< grid index of the neighbour it was warm-started from; −1: none on the grid
  /// Speed of the solution it was warm-started from (a grid neighbour or, in the bisection,
  /// the last feasible speed); NaN: the study's start.
  double warm_from_speed_mps = std::numeric_limits<double>::quiet_NaN();
  bool feasible = false;  ///< every constraint within the solver's feasibility tolerance
  SolveResult result;
};

struct SweepResult {
  std::vector<SweepPoint> points;      ///< one per grid speed, in grid order
  std::vector<SweepPoint> refinement;  ///< the bisection's solves, in order
  /// Largest speed with a feasible solution (grid and refinement); NaN if none.
  double largest_feasible_speed_mps = 0.0;
  /// Smallest speed above it found infeasible (NaN if the grid's last speed is feasible).
  double smallest_infeasible_speed_mps = 0.0;
  int rounds = 0;
  int solves = 0;        ///< every solve run, kept or not (grid, warm starts, bisection)
  long evaluations = 0;  ///< their evaluations of cost and constraints, summed
  double wall_time_s = 0.0;
  bool cancelled = false;
};

/// Parses "FROM:TO:STEP" (m/s) into the grid FROM, FROM + STEP, … ≤ TO (+ a rounding
/// allowance). Throws std::invalid_argument naming what is wrong.
std::vector<double> parseSpeedRange(const std::string& text);

/// Called after each finished solve (from worker threads, one call at a time).
using SweepProgress = std::function<void(const SweepPoint& point, bool kept, const char* phase)>;

SweepResult runSpeedSweep(const PreparedStudy& study, const SweepSettings& settings,
                          const SweepProgress& progress = {},
                          const std::atomic<bool>* cancel = nullptr);

}  // namespace gs
