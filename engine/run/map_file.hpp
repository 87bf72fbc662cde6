#pragma once
// Reading a design map back (issue #16, part 5: "maps from the CLI open in the app"): a
// map.json that `gaitstudio-cli map` or `merge` wrote, with each point's gait re-evaluated
// from its solution's parameters for its own study (the base study with the point's settings),
// so that the app can show the map and open any point's gait as if it had run the map itself.

#include <memory>
#include <string>

#include "run/design_map.hpp"

namespace gs {

struct OpenedMap {
  std::shared_ptr<const PreparedStudy> prepared;  ///< the base study, prepared
  MapResult result;        ///< every point, in grid order; prepared[k] where it has a gait
  std::string study_path;  ///< $.study: the base study's file when the map was run
  int merged_shards = 0;   ///< a merged map's shard count ($.merge.shards); 0 for one run
  int jobs = 1;            ///< $.jobs: the threads it ran on
};

/// Reads map.json at `path` (format gaitstudio.map, version 1, at most 512 MiB). The base
/// study's model is found as the map's run found it: its URDF relative to the folder of $.study
/// (the map file's own folder when that is missing). Throws std::invalid_argument naming the
/// file, the key and what is wrong: not a map, a part of one (a shard: merge the parts first),
/// a point outside the grid or given twice, a point's settings the study refuses, a solution
/// whose parameters do not fit or cannot be evaluated.
OpenedMap openMapFile(const std::string& path);

}  // namespace gs
