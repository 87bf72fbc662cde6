#pragma once
// A sweep's files (docs/file-formats.md): sweep.csv, sweep.json ("gaitstudio.sweep"
// version 1) and one result file per evaluated point, as `gaitstudio-cli sweep` and the
// app's sweep export write them; and sweep.json read back as the SweepResult it was, so that
// the app shows it as if it had run it.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "run/prepared_study.hpp"
#include "run/sweep.hpp"

namespace gs {

/// The files of `sweep` (solved from `prepared`, the base study; `study_path` is recorded as
/// $.study, absolute), as (file name, text): the result files (result-v<speed>.json for
/// grid points, with as many decimals as the grid step needs and at least 4;
/// result-refine<k>-v<speed>.json, 8 decimals, for refinement solves), then sweep.csv and
/// sweep.json. Nothing is written. `jobs` is recorded as $.jobs, and the result files are built
/// on that many threads (the texts do not depend on it).
std::vector<std::pair<std::string, std::string>> sweepFiles(const PreparedStudy& prepared,
                                                            const SweepResult& sweep,
                                                            const std::string& study_path,
                                                            int jobs);

struct OpenedSweep {
  /// The first point's study (every point's study is this one with its own imposed speed);
  /// null when no point has a result file.
  std::shared_ptr<const PreparedStudy> prepared;
  SweepResult result;
  std::string study_path;  ///< $.study: the base study file the sweep was run on
};

/// Reads sweep.json and, for each point with one, its result file (openResultFile, from
/// the sweep file's folder): status, J and feasibility as written, each solve re-evaluated
/// at its parameters. A point without a result file (nothing could be evaluated) keeps its
/// status with an empty evaluation. Throws std::invalid_argument naming the file and the
/// key (or the result file) at fault.
OpenedSweep openSweepFile(const std::string& path);

}  // namespace gs
