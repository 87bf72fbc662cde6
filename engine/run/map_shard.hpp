#pragma once
// A design map beyond one machine (issue #16, part 3): the parts `map --shard K/N` writes
// (run/design_map.hpp, MapShard: contiguous blocks of the point order, numbered from 0) merged
// into the map.json and map.csv one run writes, and the Slurm job scripts that run the N
// shards as a job array and the merge after them.
//
// What a merge cannot reproduce: a single run warm-starts a point from every grid neighbour,
// a shard only from those in its own slice. A point with a neighbour in another shard (listed
// in the merged map.json's "merge" block) may therefore keep another solve than a single run
// would; in a single run a different solve there can also be the warm start of its other
// neighbours in later rounds. The map's totals are the parts': rounds the largest, solves and
// evaluations the sums, jobs the largest, wall_time_s the largest (the map's time with every
// shard running at once), cancelled if any part was.

#include <string>
#include <utility>
#include <vector>

namespace gs {

struct MergedMap {
  /// (file name, text): map.csv, map.json and every result-<k>.json the parts hold.
  std::vector<std::pair<std::string, std::string>> files;
  std::string study;  ///< the study file's path, as the parts record it
  int shards = 0;
  int points = 0;
  int feasible_points = 0;
  bool cancelled = false;
  /// Grid indices of the points with a grid neighbour in another shard, increasing.
  std::vector<int> cross_shard_points;
};

/// Reads the part in each folder (its map.json with a "shard" block, its map.csv, the result
/// files map.json names) and merges them. Throws std::invalid_argument, one line naming the
/// file and what is wrong, unless every part is a gaitstudio.map version 1 part of the same
/// base study, axes, max-speed and round settings and shard count N, each of the shards 0 … N−1
/// is there exactly once, and every grid point is in exactly one part (at the place the
/// slicing rule puts it).
MergedMap mergeMapParts(const std::vector<std::string>& dirs);

struct SlurmMapJob {
  std::string cli;                    ///< gaitstudio-cli, absolute
  std::vector<std::string> map_args;  ///< `map`'s options for every shard (no --shard, --out)
  std::string out_dir;                ///< absolute: the parts go to shard-K, the merge here
  int shards = 1;
  int cpus_per_task = 1;
  std::string job_name;  ///< Slurm's --job-name (the merge's gets "-merge")
};

/// The job scripts, as (file name in out_dir, text): map-shards.sbatch (a job array
/// --array=0-(N-1), one shard a task, --cpus-per-task, --output in out_dir), map-merge.sbatch
/// (gaitstudio-cli merge of the N parts into out_dir) and submit-slurm.sh, which submits the
/// array and then the merge with --dependency=afterok:<array job> (extra arguments, such as
/// --partition or --account, go to both sbatch calls). Only standard sbatch options. Throws
/// std::invalid_argument for an out_dir an #SBATCH line cannot hold (whitespace, quotes, %, \).
std::vector<std::pair<std::string, std::string>> slurmMapScripts(const SlurmMapJob& job);

}  // namespace gs
