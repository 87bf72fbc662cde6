#pragma once
// Result files of a solve (docs/file-formats.md): result.json ("gaitstudio.result" version
// 1, whose key names are a public contract) and samples.csv (one row per sample, every
// column named with its unit). Texts are built in memory; writeResultFiles writes them
// atomically, all or nothing.

#include <string>

#include "run/prepared_study.hpp"

namespace gs {

/// result.json's text for `result`, a solve of `prepared`'s problem.
std::string resultToJson(const PreparedStudy& prepared, const SolveResult& result);

/// samples.csv's text: t_s, then q, qd, qdd and torque of each joint (chain order, URDF
/// names), ground force and moment (in S, about S's origin) and the CoP (x, y in S; empty
/// where the foot carries no load).
std::string samplesToCsv(const PreparedStudy& prepared, const SolveResult& result);

/// Writes `dir`/result.json and `dir`/samples.csv (the folder is created if missing).
void writeResultFiles(const PreparedStudy& prepared, const SolveResult& result, const std::string& dir);

/// What a warm start needs from a result file: its parameter vector and the model it was
/// solved for. Throws std::invalid_argument naming the file and the key at fault.
struct ResultParameters {
  Eigen::VectorXd parameters;
  std::vector<std::string> joints;
  std::string stance_sole;
  int segments = 0;
};
ResultParameters readResultParameters(const std::string& path);

/// readResultParameters, then checks it fits `prepared` (same joints in the same order,
/// same stance sole, same n); returns the parameter vector.
Eigen::VectorXd warmStartFromResult(const PreparedStudy& prepared, const std::string& path);

}  // namespace gs
