// The generated humanoids (models/humanoids/) in the 3D view's renderer, under Mesa llvmpipe
// (xvfb-run): every visual mesh of each robot is read (STL in millimetres, OBJ, Collada; none
// replaced by a box), the robot fills the frame upright, and it moves along its gait: the
// solved gait of the study `init` writes for it. Locked joints are drawn at their study
// posture. PNGs land in GAITSTUDIO_TEST_OUTPUT_DIR.

#include <QtTest>

#include <QDir>
#include <QImage>

#include "optim/solver.hpp"
#include "run/prepared_study.hpp"
#include "run/study_defaults.hpp"
#include "ui/core/gait_view_data.hpp"
#include "ui/render/offscreen.hpp"
#include "ui/render/robot_scene.hpp"

using namespace gs;
using namespace gs::ui;

namespace {

const QSize kSize(360, 480);

std::string humanoidUrdf(const std::string& name) {
  return std::string(GAITSTUDIO_MODELS_DIR) + "/humanoids/" + name + "_description/urdf/" + name +
         ".urdf";
}

/// Rows and count of the pixels that differ from `background` by more than a few levels.
struct Coverage {
  int pixels = 0, top = -1, bottom = -1;
};
Coverage coverage(const QImage& img, const QImage& background) {
  Coverage c;
  for (int y = 0; y < img.height(); ++y) {
    for (int x = 0; x < img.width(); ++x) {
      const QRgb p = img.pixel(x, y), q = background.pixel(x, y);
      if (std::abs(qRed(p) - qRed(q)) + std::abs(qGreen(p) - qGreen(q)) +
              std::abs(qBlue(p) - qBlue(q)) <=
          24)
        continue;
      ++c.pixels;
      if (c.top < 0) c.top = y;
      c.bottom = y;
    }
  }
  return c;
}

}  // namespace

class TestRenderHumanoids : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void everyHumanoidRendersUprightWithItsMeshesAndMoves_data() {
    QTest::addColumn<QString>("robot");
    for (const char* r : {"atlas10", "cad10", "valkyrie35"}) QTest::newRow(r) << QString(r);
  }
  void everyHumanoidRendersUprightWithItsMeshesAndMoves() {
    QFETCH(QString, robot);
    // The study `init` writes (the bundled atlas10 and cad10 studies are that study).
    const NewStudy made = newStudyForUrdf(humanoidUrdf(robot.toStdString()));
    const auto prepared = PreparedStudy::prepare(made.scaled.study, ".");
    const SolveResult solved = solveGait(prepared->chain(), prepared->problem(),
                                         prepared->startingPoint(), prepared->study().solver);
#ifndef GAITSTUDIO_SANITIZER_BUILD
    // (The sanitizer builds round differently and may take another path: there the returned
    // point is drawn whatever its status; OwnRobotSolve checks convergence.)
    QVERIFY2(solved.status == SolveStatus::Converged, solved.message.c_str());
#endif
    QVERIFY2(!solved.evaluation.step.t_s.empty(), solved.message.c_str());
    const GaitViewData view = GaitViewData::from(*prepared, solved);

    std::vector<std::string> warnings;
    RobotScene scene = RobotScene::load(prepared->model(), &warnings);
    QVERIFY2(warnings.empty(), warnings.empty() ? "" : warnings.front().c_str());
    std::size_t urdf_meshes = 0;
    for (const auto& l : prepared->model().links()) urdf_meshes += l.meshes.size();
    QCOMPARE(scene.visuals().size(), urdf_meshes);  // every mesh drawn, none substituted
    scene.setGait(view);

    OffscreenRenderer r(scene.visuals(), kSize, 4);
    Camera cam;
    cam.yaw_rad = -1.1;
    cam.frame(scene.playbackBounds(1), double(kSize.width()) / kSize.height());
    auto frame = [&](double t, bool meshes) {
      FrameState f;
      f.pose = scene.poseAt(t, 1);
      f.show_meshes = meshes;
      f.show_stick_figure = false;
      f.show_grid = false;
      f.show_support_polygon = false;
      return r.render(cam, f);
    };
    const QImage empty = frame(0.0, false);
    const QImage early = frame(0.0, true), late = frame(0.5 * view.step_duration_s, true);
    // Saved first: the picture is what to look at when a check below fails.
    QDir().mkpath(QStringLiteral(GAITSTUDIO_TEST_OUTPUT_DIR));
    QVERIFY(
        early.save(QStringLiteral(GAITSTUDIO_TEST_OUTPUT_DIR) + "/render-" + robot + "-gait.png"));
    const Coverage c = coverage(early, empty);
    qInfo("%s: %zu meshes, %d of %d pixels, rows %d to %d", qPrintable(robot), urdf_meshes,
          c.pixels, kSize.width() * kSize.height(), c.top, c.bottom);
    // Framed with the whole cycle's travel in view (a stride of 0.8 to 1.3 m): it stands tall
    // in the picture (measured: rows 123 to 362 of 480, 4.8 to 5.2 % of the pixels).
    QVERIFY(c.pixels > 0.03 * kSize.width() * kSize.height());
    QVERIFY(c.bottom - c.top > 0.4 * kSize.height());
    QVERIFY(coverage(late, early).pixels > 300);  // and it moves
    QCOMPARE(r.firstGlError(), 0u);
  }

  // Locked joints are drawn at their study posture: atlas10's arms raised forward
  // (shoulder pitch −1.2 rad) reach further forward and higher than hanging down.
  void lockedJointsAreDrawnAtTheirPosture() {
    auto scene = [](double shoulder_pitch) {
      NewStudy made = newStudyForUrdf(humanoidUrdf("atlas10"));
      made.scaled.study.biped.locked_joints["l_shoulder_pitch"] = shoulder_pitch;
      made.scaled.study.biped.locked_joints["r_shoulder_pitch"] = shoulder_pitch;
      const auto prepared = PreparedStudy::prepare(made.scaled.study, ".");
      return RobotScene::load(prepared->model());
    };
    const RobotScene down = scene(0.0), forward = scene(-1.2);
    const Eigen::AlignedBox3d b_down = down.bounds(down.poseAt(0.0)),
                              b_fwd = forward.bounds(forward.poseAt(0.0));
    qInfo("front of the robot at x %.3f m with the arms down, %.3f m raised", b_down.max().x(),
          b_fwd.max().x());
    QVERIFY(b_fwd.max().x() > b_down.max().x() + 0.1);
  }
};

QTEST_MAIN(TestRenderHumanoids)
#include "test_ui_render_humanoids.moc"
