// RobotScene (no GL): visual poses are the engine's forward kinematics; multi-step playback by
// the leg exchange is continuous (half step m's end is half step m+1's start, link by link),
// each odd half step is the mirror image of the even one, and a missing mesh is named.
// GaitPlayback's clock (no timer needed: advance()).

#include <QtTest>

#include <cmath>
#include <fstream>
#include <sstream>

#include "render_fixtures.hpp"
#include "ui/render/camera.hpp"
#include "ui/render/gait_playback.hpp"
#include "ui/render/robot_scene.hpp"
#include "ui_fixtures.hpp"

using namespace gs;
using namespace gs::ui;

namespace {

double poseDistance(const Pose& a, const Pose& b) {
  return (a.p_AB - b.p_AB).norm() + (a.R_AB - b.R_AB).norm();
}

using test::paperScene;

/// "r_thigh" <-> "l_thigh"; names without a side map onto themselves.
std::string mirrorName(const std::string& n) {
  if (n.rfind("r_", 0) == 0) return "l_" + n.substr(2);
  if (n.rfind("l_", 0) == 0) return "r_" + n.substr(2);
  return n;
}

}  // namespace

class TestRobotScene : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void visualPosesAreTheEnginesForwardKinematics() {
    const test::SolvedPaper& p = test::solvedPaper();
    const RobotScene& scene = paperScene();
    const StanceChain& chain = p.prepared->chain();  // an independent instance of chain A
    const Model& model = p.prepared->model();
    QCOMPARE(scene.visuals().size(), std::size_t(13));
    for (double t : {0.0, 0.1, 0.29, p.view.step_duration_s}) {
      const RobotPose pose = scene.poseAt(t, 1);
      ChainData data;
      forwardKinematics(chain, data, p.view.qAt(t));
      QCOMPARE(pose.X_W_visual.size(), scene.visuals().size());
      for (std::size_t i = 0; i < scene.visuals().size(); ++i) {
        const LinkVisual& v = scene.visuals()[i];
        const Pose X =
            framePose_S(chain, data, chain.frameIndex(model.links()[v.link].name)) * v.X_L_visual;
        QVERIFY2(poseDistance(pose.X_W_visual[i], X) < 1e-12, model.links()[v.link].name.c_str());
      }
      for (int k = 0; k <= kChainBodies; ++k)
        QVERIFY((pose.p_W_chain_m[k] - data.X_S_body[k].p_AB).norm() < 1e-12);
      QVERIFY((pose.p_W_com_m - centerOfMass_S(chain, data)).norm() < 1e-12);
      QVERIFY(poseDistance(pose.X_W_stance_sole, Pose{}) == 0.0);
    }
  }

  // What E maps: E q is the mirror posture's URDF joint values *in chain A's order*; in the
  // other sole's chain they are re-ordered by joint. The naive reading (E q used directly
  // as the other chain's q) breaks continuity, checked here so nobody "simplifies" it back.
  void legExchangeContinuesEveryHalfStep() {
    const RobotScene& scene = paperScene();
    const double T = scene.stepDuration_s();
    for (int m = 0; m < 5; ++m) {
      const RobotPose end = scene.poseInStep(m, T);
      const RobotPose start = scene.poseInStep(m + 1, 0.0);
      QCOMPARE(start.stance_is_first_sole, m % 2 == 1);
      // The swing sole at T_s of half step m is the stance sole of half step m + 1 …
      QVERIFY(poseDistance(end.X_W_swing_sole, start.X_W_stance_sole) < 1e-12);
      // … it landed flat on the ground …
      QVERIFY(std::abs(start.X_W_stance_sole.p_AB.z()) < 1e-6);
      QVERIFY((start.X_W_stance_sole.R_AB.col(2) - Eigen::Vector3d::UnitZ()).norm() < 1e-6);
      // … the old stance sole is the new swing sole, still where it stood …
      QVERIFY2(
          poseDistance(start.X_W_swing_sole, end.X_W_stance_sole) < 1e-6,
          qPrintable(QString::number(poseDistance(start.X_W_swing_sole, end.X_W_stance_sole))));
      // … and every link is where it was: one posture, re-rooted.
      for (std::size_t i = 0; i < end.X_W_visual.size(); ++i) {
        QVERIFY(poseDistance(end.X_W_visual[i], start.X_W_visual[i]) < 1e-6);
      }
    }
    // The naive reading of E for half step 1 is not continuous.
    const test::SolvedPaper& p = test::solvedPaper();
    ChainData data;
    forwardKinematics(scene.chain(false), data, p.view.leg_exchange * p.view.qAt(0.0));
    const Pose naive_swing = scene.X_W_stanceSole(1) * data.X_S_body[kChainBodies];
    const double naive_miss_m =
        (naive_swing.p_AB - scene.poseInStep(0, T).X_W_stance_sole.p_AB).norm();
    qInfo("E q used directly as the other chain's q puts the swing sole %.4f m off", naive_miss_m);
    QVERIFY(naive_miss_m > 1e-3);
  }

  // Half step 1 seen from its stance sole is half step 0 mirrored (y -> -y), link by link.
  void oddHalfStepsAreTheMirrorImage() {
    const RobotScene& scene = paperScene();
    const Model& model = test::solvedPaper().prepared->model();
    const Eigen::Matrix3d M = Eigen::Vector3d(1, -1, 1).asDiagonal();
    for (double t : {0.0, 0.2, 0.45}) {
      const RobotPose a = scene.poseInStep(0, t), b = scene.poseInStep(1, t);
      const Pose S_b_inv = b.X_W_stance_sole.inverse();
      for (std::size_t i = 0; i < scene.visuals().size(); ++i) {
        const std::string mirror = mirrorName(model.links()[scene.visuals()[i].link].name);
        std::size_t j = 0;
        while (model.links()[scene.visuals()[j].link].name != mirror) ++j;
        const Eigen::Vector3d p_a = a.X_W_visual[i].p_AB;              // S of half step 0 = W
        const Eigen::Vector3d p_b = (S_b_inv * b.X_W_visual[j]).p_AB;  // in S of half step 1
        QVERIFY2((p_b - M * p_a).norm() < 1e-9, mirror.c_str());
      }
    }
  }

  // The landing sole may turn about z (the rear sole yaw is an optimisation parameter, §3.1):
  // the mirror half step turns it back, so a full step (two half steps) keeps the heading and
  // full steps repeat by translation.
  void fullStepsRepeatByTranslation() {
    const RobotScene& scene = paperScene();
    const Pose S1 = scene.X_W_stanceSole(1), S2 = scene.X_W_stanceSole(2),
               S4 = scene.X_W_stanceSole(4);
    const Pose S6 = scene.X_W_stanceSole(6);
    QVERIFY(S1.p_AB.x() > 0.01);
    QVERIFY(S1.p_AB.y() > 0.0);  // the left sole lands left of the right one
    QVERIFY((S2.R_AB - Eigen::Matrix3d::Identity()).norm() < 1e-9);
    QVERIFY((S4.p_AB - 2 * S2.p_AB).norm() < 1e-9);
    QVERIFY((S6.p_AB - 3 * S2.p_AB).norm() < 1e-9);
    QVERIFY(S2.p_AB.x() > 1.5 * S1.p_AB.x());
    qInfo(
        "half step: the left sole lands at (%.4f, %.4f) m, turned %.4f rad about z; full step: "
        "(%.4f, %.4f) m "
        "(view data: half step length %.4f m)",
        S1.p_AB.x(), S1.p_AB.y(), std::atan2(S1.R_AB(1, 0), S1.R_AB(0, 0)), S2.p_AB.x(),
        S2.p_AB.y(), test::solvedPaper().view.half_step_length_m);
  }

  void playbackTimeSelectsTheHalfStep() {
    const RobotScene& scene = paperScene();
    const double T = scene.stepDuration_s();
    QCOMPARE(scene.poseAt(-1.0, 3).half_step, 0);
    QCOMPARE(scene.poseAt(0.5 * T, 3).half_step, 0);
    QCOMPARE(scene.poseAt(T, 3).half_step, 1);
    QCOMPARE(scene.poseAt(2.5 * T, 3).half_step, 2);
    QCOMPARE(scene.poseAt(99.0, 3).half_step, 2);
    QCOMPARE(scene.poseAt(99.0, 3).t_in_step_s, T);
    QVERIFY(std::abs(scene.poseAt(1.25 * T, 3).t_in_step_s - 0.25 * T) < 1e-12);
    const Eigen::AlignedBox3d box = scene.playbackBounds(1);
    QVERIFY(!box.isEmpty());
    QVERIFY(box.sizes().z() > 0.2 && box.sizes().z() < 1.0);  // a robot of a few decimetres
    QVERIFY(box.min().z() > -1e-3);                           // nothing under the ground
  }

  void withoutAGaitShowsTheZeroPosture() {
    RobotScene scene = RobotScene::load(test::solvedPaper().prepared->model());
    QVERIFY(!scene.hasGait());
    const RobotPose pose = scene.poseAt(1.0, 4);
    QCOMPARE(pose.half_step, 0);
    QCOMPARE(pose.q_rad, Vector12d::Zero().eval());
    QCOMPARE(pose.X_W_visual.size(), scene.visuals().size());
  }

  void refusesAGaitOfAnotherShape() {
    RobotScene scene = RobotScene::load(test::solvedPaper().prepared->model());
    GaitViewData g = test::solvedPaper().view;
    g.joint_names[3] = "no_such_joint";
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, scene.setGait(g));
  }

  void aMissingMeshIsNamed() {
    std::ifstream in(GAITSTUDIO_SPEJBL_URDF);
    std::stringstream ss;
    ss << in.rdbuf();
    std::string xml = ss.str();
    const std::string from = "meshes/r_shin.stl";
    xml.replace(xml.find(from), from.size(), "meshes/no_such_shin.stl");
    const std::string dir = std::string(GAITSTUDIO_SPEJBL_URDF)
                                .substr(0, std::string(GAITSTUDIO_SPEJBL_URDF).rfind('/'));
    const Model model = Model::loadUrdfString(xml, "broken.urdf", dir);
    try {
      (void)RobotScene::load(model);
      QFAIL("no exception");
    } catch (const std::invalid_argument& e) {
      const QString what = QString::fromUtf8(e.what());
      QVERIFY2(what.contains("no_such_shin.stl") && what.contains("r_shin"), e.what());
    }
  }

  // Camera::frame puts every corner of the box inside the view, from any direction; the eye
  // is distance_m from the target; pan moves the target in the view plane, zoom the distance.
  void cameraFramesTheBox() {
    const Eigen::AlignedBox3d box = paperScene().playbackBounds(1);
    for (double aspect : {0.5, 1.0, 2.0}) {
      for (double yaw : {-1.1, 0.0, 2.0}) {
        for (double pitch : {-0.3, 0.35, 1.4}) {
          Camera c;
          c.yaw_rad = yaw;
          c.pitch_rad = pitch;
          c.frame(box, aspect);
          QVERIFY(std::abs((c.eye_W_m() - c.target_W_m).norm() - c.distance_m) < 1e-12);
          const QSize size(int(400 * aspect), 400);
          const QMatrix4x4 vp = c.projection(size) * c.view();
          double extent = 0.0;
          for (int i = 0; i < 8; ++i) {
            const Eigen::Vector3d p = box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i));
            const QVector4D q = vp.map(QVector4D(float(p.x()), float(p.y()), float(p.z()), 1.0f));
            QVERIFY(q.w() > 0.0f);
            extent = std::max(
                {extent, double(std::abs(q.x() / q.w())), double(std::abs(q.y() / q.w()))});
            QVERIFY(q.z() / q.w() > -1.0f && q.z() / q.w() < 1.0f);
          }
          QVERIFY2(extent < 1.0 && extent > 0.3, qPrintable(QString::number(extent)));
        }
      }
    }
    Camera c;
    c.frame(box);
    const Eigen::Vector3d eye = c.eye_W_m(), target = c.target_W_m;
    c.pan(10, 0, 400);
    QVERIFY(std::abs((c.target_W_m - target).dot(eye - target)) < 1e-12);  // in the view plane
    QVERIFY((c.target_W_m - target).norm() > 0.0);
    const double d = c.distance_m;
    c.zoom(1);
    QVERIFY(std::abs(c.distance_m - 0.85 * d) < 1e-12);
    c.orbit(0, 1e6);
    QVERIFY(c.pitch_rad < 1.5708);  // clamped short of the pole: the view matrix stays defined
  }

  void playbackClock() {
    GaitPlayback pb;
    QSignalSpy times(&pb, &GaitPlayback::timeChanged);
    pb.setTime(1.0);
    QCOMPARE(pb.time_s(), 0.0);  // no gait: nothing to play
    pb.setStepDuration(0.5);
    pb.setHalfSteps(3);
    QCOMPARE(pb.duration_s(), 1.5);
    pb.setTime(0.7);
    QCOMPARE(pb.time_s(), 0.7);
    pb.setSpeed(2.0);
    pb.setLoop(true);
    pb.advance(0.5);  // 0.7 + 1.0 wraps to 0.2
    QVERIFY(std::abs(pb.time_s() - 0.2) < 1e-12);
    pb.setLoop(false);
    pb.play();
    QVERIFY(pb.isPlaying());
    pb.advance(10.0);
    QCOMPARE(pb.time_s(), 1.5);
    QVERIFY(!pb.isPlaying());  // stopped at the end
    pb.setHalfSteps(1);
    QCOMPARE(pb.time_s(), 0.5);
    QVERIFY(times.count() >= 4);
    QCOMPARE(times.last().at(0).toDouble(), 0.5);
  }
};

QTEST_GUILESS_MAIN(TestRobotScene)
#include "test_ui_robot_scene.moc"
