// GaitViewData: the shared view of a solved half step holds the solve's numbers unchanged,
// in chain order, with the study's limits and sole.

#include <QtTest>

#include <cmath>

#include "ui_fixtures.hpp"

using namespace gs;
using namespace gs::ui;

class TestViewData : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void holdsTheSolve() {
    const test::SolvedPaper& p = test::solvedPaper();
    const GaitViewData& v = p.view;
    QCOMPARE(QString::fromStdString(v.status), QStringLiteral("converged"));
    QCOMPARE(v.cost_J, p.result.evaluation.cost_J);
    QCOMPARE(v.t_s.size(), std::size_t(50));
    QCOMPARE(v.q_rad.size(), v.t_s.size());
    QCOMPARE(v.torque_Nm.size(), v.t_s.size());
    QCOMPARE(v.force_S_N.size(), v.t_s.size());
    QCOMPARE(v.t_s.back(), 0.58);
    QCOMPARE(v.sole_length_m, 0.18);
    QCOMPARE(v.sole_width_m, 0.11);
    QCOMPARE(v.friction_coefficient, 0.7);
    QCOMPARE(QString::fromStdString(v.joint_names[0]),
             QString::fromStdString(p.prepared->chain().joints()[0].name));
    for (std::size_t k = 0; k < v.t_s.size(); ++k) {
      QCOMPARE(v.torque_Nm[k], p.result.evaluation.torque_Nm[k]);
      QCOMPARE(v.force_S_N[k], p.result.evaluation.ground[k].force_S_N);
    }
    QVERIFY(v.min_cop_margin_m > 0.0);
    QVERIFY(v.weight_N > 20.0 && v.weight_N < 21.0);
    QVERIFY(!v.active_constraints.empty());
    // What limits it: the engine's groups as lines (optim/limits.hpp), binding only here.
    QVERIFY(!v.what_limits.empty());
    for (const GaitViewData::Limit& l : v.what_limits) {
      QVERIFY(!l.violated);
      QVERIFY(!l.text.empty());
    }
  }
  void interpolatesBetweenSamples() {
    const GaitViewData& v = test::solvedPaper().view;
    QCOMPARE(v.qAt(-1.0), v.q_rad.front());
    QCOMPARE(v.qAt(10.0), v.q_rad.back());
    QCOMPARE(v.qAt(v.t_s[7]), v.q_rad[7]);
    const double mid = 0.5 * (v.t_s[7] + v.t_s[8]);
    QVERIFY((v.qAt(mid) - 0.5 * (v.q_rad[7] + v.q_rad[8])).norm() < 1e-12);
    QCOMPARE(v.sampleAt(v.t_s[12] + 1e-6), std::size_t(12));
    QCOMPARE(v.sampleAt(1e9), v.t_s.size() - 1);
  }
  void frictionRatioIsTangentialOverNormal() {
    const GaitViewData& v = test::solvedPaper().view;
    const Eigen::Vector3d f = v.force_S_N[10];
    QVERIFY(std::abs(v.frictionRatio(10) - std::hypot(f.x(), f.y()) / f.z()) < 1e-15);
    QVERIFY(v.frictionRatio(10) < v.friction_coefficient);
  }
};

QTEST_GUILESS_MAIN(TestViewData)
#include "test_ui_view_data.moc"
