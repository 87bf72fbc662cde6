#pragma once
// The solved paper half step as a RobotScene (meshes loaded once per test program).

#include "ui/render/robot_scene.hpp"
#include "ui_fixtures.hpp"

namespace gs::ui::test {

inline const RobotScene& paperScene() {
  static const RobotScene s = [] {
    RobotScene r = RobotScene::load(solvedPaper().prepared->model());
    r.setGait(solvedPaper().view);
    return r;
  }();
  return s;
}

}  // namespace gs::ui::test
