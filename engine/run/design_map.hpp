#pragma once
// Design studies (issue #16): the base study with one or two of its settings varied over a
// grid, every grid point solved. "What sole length and servo speed do I need to walk at
// 0.4 m/s?" is a map of sole length x all-joint velocity limit with the largest feasible
// speed at each point.
//
// The schedule is the speed sweep's (run/sweep.hpp), on the grid's neighbours: round 0 solves
// every point from its own study's start; each later round re-solves point i from the
// round-before solution of each grid neighbour (one step along one axis) that changed in that
// round, and keeps a result only if it is better (feasible where the current one is not, or
// feasible with a J lower by more than a relative 1e-6). A neighbour whose parameter vector
// has another size (the map varies timing.segments) is not a start. Every solve reads only
// the previous round's results, so the thread count changes the wall time, never the answer.
// With max_speed, each point's largest feasible imposed speed is then found by a speed sweep
// of that point's study (one thread per point).

#include <atomic>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "run/prepared_study.hpp"
#include "run/result.hpp"
#include "run/sweep.hpp"

namespace gs {

/// One varied setting: a study field by its key, and the values it takes (increasing).
struct MapAxis {
  /// "contact.sole_length_m", "timing.step_duration_s", "speed.imposed_mps", "geometry.*",
  /// one joint's limit "joints.r_knee.effort_Nm", or every chain joint's at once
  /// "joints.*.velocity_radps": docs/design-studies.md.
  std::string key;
  std::vector<double> values;
};

/// "KEY=FROM:TO:STEP" (or "KEY=V", one value) into an axis; the grid as the sweep's
/// (parseSpeedRange rules, any sign). Throws std::invalid_argument naming what is wrong.
MapAxis parseMapAxis(const std::string& text);

/// `study` with the field `key` set to `value`, checked as a study file's field is (its range,
/// an integer where the file wants one); `chain` names the joints "joints.*" expands to and a
/// joint key must name. Throws std::invalid_argument naming the key and the value.
Study studyWithSetting(const Study& study, const StanceChain& chain, const std::string& key,
                       double value);

/// The keys studyWithSetting takes for `prepared` (every numeric field of its study file but
/// the format's own, each chain joint's four limits, and "joints.*.<limit>"), in file order.
std::vector<std::string> mapKeys(const PreparedStudy& prepared);

/// One of N deterministic slices of a map's grid (issue #16, part 3; run/map_shard.hpp merges
/// them): shard `index`, numbered from 0 (0 … count − 1, as SLURM_ARRAY_TASK_ID of
/// --array=0-(N-1)), holds the contiguous block [⌊index·P/count⌋, ⌊(index+1)·P/count⌋) of
/// the P points in the point order (the first axis varying fastest), so that most of a
/// point's warm-start neighbours are in its own slice.
struct MapShard {
  int index = 0;
  int count = 1;
};

/// The first point and one past the last point of `shard` in a grid of `points` points.
/// Throws std::invalid_argument naming --shard K/N unless 1 <= N <= points (no empty
/// shard) and 0 <= K < N.
std::pair<int, int> shardPoints(int points, const MapShard& shard);

/// The grid neighbours of grid point k (one step along one axis) in a grid of n0 x n1 points
/// (the first axis fastest; n1 = 1 for one axis), increasing.
std::vector<int> mapNeighbours(int n0, int n1, int k);

/// "K/N" (K from 0) into a shard; throws std::invalid_argument naming the text otherwise.
/// The range against the grid is shardPoints' check.
MapShard parseMapShard(const std::string& text);

struct MapSettings {
  std::vector<MapAxis> axes;  ///< one or two
  int jobs = 1;
  int max_rounds = 0;  ///< warm-start rounds after round 0; 0: as many as points
  /// Also each point's largest feasible imposed speed (speed_sweep's grid and k-section).
  bool max_speed = false;
  SweepSettings speed_sweep;  ///< for max_speed; its jobs is ignored (one thread per point)
  /// Only this slice's points, the warm-start schedule within it (a neighbour in another
  /// slice is not a start); none: the whole grid.
  std::optional<MapShard> shard;
};

struct MapPoint {
  std::vector<int> index;      ///< per axis
  std::vector<double> values;  ///< per axis, the varied settings' values
  /// Why the point could not be posed (a value the study refuses there, a model that cannot
  /// be prepared); empty when it was solved.
  std::string error;
  /// The kept solve; its warm_from is the grid index (in a whole map's MapResult::points) of
  /// the neighbour it started from, −1 for the point's own start.
  SweepPoint solve;
  /// With max_speed: the speed sweep's largest feasible speed and the smallest infeasible one
  /// above it (NaN when none).
  double largest_feasible_speed_mps = std::numeric_limits<double>::quiet_NaN();
  double smallest_infeasible_speed_mps = std::numeric_limits<double>::quiet_NaN();
  int speed_sweep_solves = 0;
  std::string max_speed_error;  ///< why the point's speed sweep could not run, if it could not
};

struct MapResult {
  std::vector<MapAxis> axes;
  std::optional<SweepSettings> speed_sweep;  ///< with max_speed: the sweep each point had
  std::vector<MapPoint> points;              ///< the first axis varying fastest
  std::optional<MapShard> shard;             ///< with a shard: points holds only its slice
  int first_point = 0;                       ///< the grid index of points[0]
  int max_rounds = 0;                        ///< the setting (0: as many as grid points)
  /// The points' studies, prepared (null where MapPoint::error says why).
  std::vector<std::shared_ptr<const PreparedStudy>> prepared;
  int rounds = 0;
  int solves = 0;  ///< every solve, the max-speed sweeps' included
  long evaluations = 0;
  double wall_time_s = 0.0;
  bool cancelled = false;
};

/// Called once per solve (phase "start" or "warm", kept or not), once per point's speed sweep
/// ("max-speed") and once per point that cannot be posed ("not posed", `prepared` null), from
/// the thread that ran it, one call at a time. `prepared` is the point's own study (its
/// limits, for the point's figures), valid while the map runs.
using MapProgress = std::function<void(const MapPoint& point, bool kept, const char* phase,
                                       const PreparedStudy* prepared)>;

/// Throws std::invalid_argument for bad settings (no axis or more than two, an empty axis,
/// the same key twice or a joint's limit with every joint's, a key studyWithSetting refuses at
/// the grid's first value, more than 10,000 points, max_speed with speed.imposed_mps on an
/// axis or without speeds, jobs < 1, a shard shardPoints refuses); runDesignMap checks them
/// before anything else.
void checkMapSettings(const PreparedStudy& base, const MapSettings& settings);

MapResult runDesignMap(const PreparedStudy& base, const MapSettings& settings,
                       const MapProgress& progress = {}, const std::atomic<bool>* cancel = nullptr);

/// A solved point's figures, as map.csv and the app show them.
struct MapPointFigures {
  ResultSummary summary;  ///< summarizeResult: CoP margin, impulse, energy, …
  /// Per chain joint, max |Γ| over the samples / its effort limit, max |q̇| / its velocity
  /// limit (the point's own limits).
  std::vector<double> torque_fraction, rate_fraction;
  double max_torque_fraction = 0.0;  ///< the largest of torque_fraction
};
/// The figures of `point` solved for `prepared` (its own study); nullopt without a gait (not
/// posed, or no evaluation).
std::optional<MapPointFigures> mapPointFigures(const PreparedStudy& prepared,
                                               const MapPoint& point);

/// The files of a map, as (file name, text): with `point_results`, result-<k>.json for each
/// solved point k (its index in the grid); then map.csv (one row per point, units in the
/// headers) and map.json (the base study, the axes, every point with its figures and, under
/// "solution", the result file's solution keys). `study_path` is recorded as $.study. A
/// shard's files hold its points only, and map.json a "shard" block (index, count, the grid
/// indices of its points, grid_points, max_rounds): a part for mergeMapParts.
std::vector<std::pair<std::string, std::string>> mapFiles(const PreparedStudy& base,
                                                          const MapResult& map,
                                                          const std::string& study_path, int jobs,
                                                          bool point_results);

}  // namespace gs
