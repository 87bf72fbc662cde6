#pragma once
// The paper's Fig. 8 study: the optimal J against an imposed speed v = d / T_s, over a grid
// of speeds, solved on several threads, each speed warm-started from its neighbours, and
// the largest feasible speed found by k-section past the grid's last feasible speed.
//
// The schedule is deterministic whatever the thread count: round 0 solves every speed from
// the study's starting point; each later round re-solves speed i from the round-before
// solution of each neighbour (i − 1, i + 1) that changed in that round, and keeps a result
// only if it is better (feasible where the current one is not, or feasible with a J lower by
// more than a relative 1e-6).
// Rounds stop when nothing changes (or after `max_rounds`). Every solve reads only the
// previous round's results (a warm start runs the feasibility phases only when the speed had
// no feasible gait before the round), so --jobs changes the wall time, never the answer. The
// warm starts of a round are reported when the round ends, in order (by speed, the slower
// neighbour first); round 0's solves as each ends.
//
// Past the last feasible grid speed lo (and below the next grid speed hi), each refinement
// round solves `refine_points` speeds evenly inside (lo, hi) side by side, each warm-started
// from lo's solution; the largest feasible one becomes lo and the speed above it hi. The
// number of speeds per round is a setting, not the thread count, so that the answer does not
// depend on --jobs either.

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
  /// Refinement rounds past the last feasible grid speed; 0: none. Each divides the bracket
  /// by refine_points + 1: 4 rounds of 2 bracket it to 1/81 of the grid step, finer than
  /// 6 bisection steps (1/64) in 4 solve times on 2 threads instead of 6.
  int refine_steps = 4;
  int refine_points = 2;  ///< speeds solved side by side in a refinement round (≥ 1)
};

struct SweepPoint {
  double speed_mps = 0.0;
  int round = 0;  ///< the round that produced the kept result
  int warm_from =
      -1;  ///< grid index of the neighbour it was warm-started from; −1: none on the grid
  /// Speed of the solution it was warm-started from (a grid neighbour or, in the refinement,
  /// the last feasible speed); NaN: the study's start.
  double warm_from_speed_mps = std::numeric_limits<double>::quiet_NaN();
  bool feasible = false;  ///< every constraint within the solver's feasibility tolerance
  SolveResult result;
};

struct SweepResult {
  std::vector<SweepPoint> points;      ///< one per grid speed, in grid order
  std::vector<SweepPoint> refinement;  ///< the refinement's solves: by round, then by speed
  /// Largest speed with a feasible solution (grid and refinement); NaN if none.
  double largest_feasible_speed_mps = 0.0;
  /// Smallest speed above it found infeasible (NaN if the grid's last speed is feasible).
  double smallest_infeasible_speed_mps = 0.0;
  int rounds = 0;
  int solves = 0;        ///< every solve run, kept or not (grid, warm starts, refinement)
  long evaluations = 0;  ///< their evaluations of cost and constraints, summed
  double wall_time_s = 0.0;
  bool cancelled = false;
};

/// Parses "FROM:TO:STEP" (m/s) into the grid FROM, FROM + STEP, … ≤ TO (+ a rounding
/// allowance). Throws std::invalid_argument naming what is wrong.
std::vector<double> parseSpeedRange(const std::string& text);

/// Called after each finished solve (from worker threads, one call at a time).
using SweepProgress = std::function<void(const SweepPoint& point, bool kept, const char* phase)>;

/// The numbers of "A:B:…" (any count); throws std::invalid_argument "SHOWN: 'x' is not a
/// number (expected EXPECTED)" for a part that is not a finite number.
std::vector<double> parseColonSeparated(const std::string& text, const std::string& shown,
                                        const std::string& expected);

/// A solve that counts as a feasible gait in a sweep or a map: it has a gait, did not fail,
/// and holds every constraint within `tol` (an iteration limit at a feasible point counts).
bool isFeasible(const SolveResult& result, double tol);
/// The warm-start rounds' rule: `a` better than `b` when feasible where b is not, or both
/// feasible and a's J lower by more than a relative 1e-6.
bool betterSolve(const SweepPoint& a, const SweepPoint& b);

SweepResult runSpeedSweep(const PreparedStudy& study, const SweepSettings& settings,
                          const SweepProgress& progress = {},
                          const std::atomic<bool>* cancel = nullptr);

}  // namespace gs
