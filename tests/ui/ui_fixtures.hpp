#pragma once
// Shared by the ui tests: one solved paper half step, computed once per test program (the
// paper study with a coarse grid solves in well under a second), and its view data.

#include <memory>
#include <string>

#include "io/study.hpp"
#include "optim/solver.hpp"
#include "run/prepared_study.hpp"
#include "ui/core/gait_view_data.hpp"

namespace gs::ui::test {

inline std::string paperStudyPath() {
  return std::string(GAITSTUDIO_RESOURCES_DIR) + "/studies/spejbl-paper.json";
}

struct SolvedPaper {
  std::unique_ptr<PreparedStudy> prepared;
  SolveResult result;
  GaitViewData view;
};

/// The paper study solved once (default settings), cached for the program's lifetime.
inline const SolvedPaper& solvedPaper() {
  static const SolvedPaper s = [] {
    SolvedPaper p;
    p.prepared = PreparedStudy::loadFile(paperStudyPath());
    p.result = solveGait(p.prepared->chain(), p.prepared->problem(), p.prepared->startingPoint(),
                         p.prepared->study().solver);
    p.view = GaitViewData::from(*p.prepared, p.result);
    return p;
  }();
  return s;
}

}  // namespace gs::ui::test
