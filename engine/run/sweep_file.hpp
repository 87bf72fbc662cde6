#pragma once
// A sweep written by `gaitstudio-cli sweep` (sweep.json, "gaitstudio.sweep" version 1, and
// its result files; docs/file-formats.md) read back as the SweepResult it was, so that the
// app shows it as if it had run it.

#include <memory>
#include <string>

#include "run/prepared_study.hpp"
#include "run/sweep.hpp"

namespace gs {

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
