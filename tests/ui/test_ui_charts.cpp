// The charts hold the solve's numbers unchanged (series against GaitViewData, limit lines
// against the study's limits, weight and μ levels), joint selection and the time cursor do
// what they say, the CoP view draws the CoP inside the sole rectangle to scale, the sweep
// chart sorts its points by feasibility and reports clicks by index.

#include <QtTest>

#include <QGraphicsTextItem>
#include <QListWidget>
#include <QScrollArea>
#include <QSet>
#include <QtCharts/QChartView>
#include <QtCharts/QLegendMarker>

#include <cmath>

#include "ui/charts/chart_export.hpp"
#include "ui/charts/cop_view.hpp"
#include "ui/charts/ground_charts.hpp"
#include "ui/charts/joint_chart.hpp"
#include "ui/charts/sweep_chart.hpp"
#include "ui/widgets/result_views.hpp"
#include "ui_fixtures.hpp"

using namespace gs;
using namespace gs::ui;

namespace {

/// Whether the series has a legend entry a reader sees. (A marker reads as hidden until its
/// chart is in a scene, so the chart visits one.)
bool markerVisible(QChart& chart, QAbstractSeries* s) {
  QGraphicsScene scene;
  scene.addItem(&chart);
  chart.resize(800, 500);
  QCoreApplication::processEvents();
  const QList<QLegendMarker*> m = chart.legend()->markers(s);
  const bool visible = !m.isEmpty() && m.front()->isVisible();
  scene.removeItem(&chart);
  return visible;
}

/// A sweep with every kind of point: grid feasible, grid infeasible, one grid point without
/// an evaluation, refinement feasible and infeasible.
SweepResult syntheticSweep() {
  SweepResult sw;
  auto point = [](double v, double J, bool feasible, bool evaluated) {
    SweepPoint p;
    p.speed_mps = v;
    p.feasible = feasible;
    if (evaluated) {
      p.result.evaluation.step.t_s = {0.0, 0.5};
      p.result.evaluation.cost_J = J;
    }
    return p;
  };
  sw.points = {point(0.10, 5.0, true, true), point(0.15, 5.5, true, true),
               point(0.20, 6.5, true, true), point(0.25, 9.0, false, true),
               point(0.30, 0.0, false, false)};
  sw.refinement = {point(0.225, 7.2, true, true), point(0.2375, 8.4, false, true)};
  sw.largest_feasible_speed_mps = 0.225;
  sw.smallest_infeasible_speed_mps = 0.2375;
  return sw;
}

}  // namespace

class TestCharts : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void jointChartsHoldTheSamplesAndLimits() {
    const GaitViewData& v = test::solvedPaper().view;
    for (JointQuantity qty :
         {JointQuantity::Position, JointQuantity::Velocity, JointQuantity::Torque}) {
      JointChart chart(v, qty);
      const std::vector<Vector12d>& values = qty == JointQuantity::Position   ? v.q_rad
                                             : qty == JointQuantity::Velocity ? v.qd_radps
                                                                              : v.torque_Nm;
      QCOMPARE(chart.jointsShown().count(), std::size_t(12));
      QVERIFY(chart.timeAxis()->titleText().contains(QStringLiteral("(s)")));
      QVERIFY(chart.valueAxis()->titleText().contains(
          qty == JointQuantity::Position   ? QStringLiteral("(rad)")
          : qty == JointQuantity::Velocity ? QStringLiteral("(rad/s)")
                                           : QStringLiteral("(N m)")));
      QCOMPARE(chart.timeAxis()->min(), 0.0);
      QCOMPARE(chart.timeAxis()->max(), v.step_duration_s);
      for (int i = 0; i < 12; ++i) {
        QLineSeries* s = chart.jointSeries(i);
        QCOMPARE(s->name(), QString::fromStdString(v.joint_names[static_cast<std::size_t>(i)]));
        QCOMPARE(s->count(), static_cast<int>(v.t_s.size()));
        for (std::size_t k = 0; k < v.t_s.size(); ++k) {
          QCOMPARE(s->at(static_cast<int>(k)).x(), v.t_s[k]);
          QCOMPARE(s->at(static_cast<int>(k)).y(), values[k](i));
        }
        QVERIFY(markerVisible(chart, s));
        const double lo = qty == JointQuantity::Position   ? v.limits.lower_rad(i)
                          : qty == JointQuantity::Velocity ? -v.limits.velocity_radps(i)
                                                           : -v.limits.effort_Nm(i);
        const double hi = qty == JointQuantity::Position   ? v.limits.upper_rad(i)
                          : qty == JointQuantity::Velocity ? v.limits.velocity_radps(i)
                                                           : v.limits.effort_Nm(i);
        // SPEJBL's URDF sets every limit, so each is drawn: two points across the half step,
        // dashed, not in the legend, in the joint's colour unless another joint shares the value.
        for (auto [line, at] :
             {std::pair{chart.lowerLimitSeries(i), lo}, std::pair{chart.upperLimitSeries(i), hi}}) {
          QVERIFY(line != nullptr);
          QCOMPARE(line->count(), 2);
          QCOMPARE(line->at(0), QPointF(0.0, at));
          QCOMPARE(line->at(1), QPointF(v.step_duration_s, at));
          QCOMPARE(line->pen().style(), Qt::DashLine);
          int sharing = 0;
          for (int o = 0; o < 12; ++o) {
            for (QLineSeries* l : {chart.lowerLimitSeries(o), chart.upperLimitSeries(o)})
              sharing += l->at(0).y() == at ? 1 : 0;
          }
          QCOMPARE(line->pen().color(),
                   sharing > 1 ? chart_style::sharedLimitColour() : s->pen().color());
          // Drawn, by this line or by the one visible line at that value (shared limits once).
          int visible_at = 0;
          for (int o = 0; o < 12; ++o) {
            for (QLineSeries* l : {chart.lowerLimitSeries(o), chart.upperLimitSeries(o)}) {
              visible_at += l->isVisible() && l->at(0).y() == at ? 1 : 0;
            }
          }
          QCOMPARE(visible_at, 1);
          QVERIFY(!markerVisible(chart, line));
          // The value axis shows the limit.
          QVERIFY(chart.valueAxis()->min() <= at && at <= chart.valueAxis()->max());
        }
        QCOMPARE(s->pen().style(), Qt::SolidLine);
      }
      // Twelve distinct colours.
      QSet<QRgb> colours;
      for (int i = 0; i < 12; ++i) colours.insert(chart.jointSeries(i)->pen().color().rgb());
      QCOMPARE(colours.size(), 12);
    }
  }

  void aLimitTheStudyDoesNotSetIsNotDrawn() {
    GaitViewData v = test::solvedPaper().view;
    v.limits.lower_rad(3) = -1e300;  // the URDF's "no range"
    v.limits.velocity_radps(4) = 0;  // the URDF's "no velocity limit"
    JointChart q(v, JointQuantity::Position), qd(v, JointQuantity::Velocity);
    QVERIFY(q.lowerLimitSeries(3) == nullptr);
    QVERIFY(q.upperLimitSeries(3) != nullptr);
    QVERIFY(qd.lowerLimitSeries(4) == nullptr && qd.upperLimitSeries(4) == nullptr);
    QVERIFY(q.valueAxis()->min() > -10);  // -1e300 did not reach the axis
  }

  void jointSelectionHidesAndShowsSeries() {
    const GaitViewData& v = test::solvedPaper().view;
    JointChart chart(v, JointQuantity::Torque);
    std::bitset<12> knees;
    knees.set(2).set(9);
    chart.setJointsShown(knees);
    QCOMPARE(chart.jointsShown(), knees);
    double lo = 1e9, hi = -1e9;
    for (int i = 0; i < 12; ++i) {
      const bool shown = knees[static_cast<std::size_t>(i)];
      QCOMPARE(chart.jointSeries(i)->isVisible(), shown);
      if (!shown)
        QVERIFY(!chart.lowerLimitSeries(i)->isVisible() && !chart.upperLimitSeries(i)->isVisible());
      QCOMPARE(markerVisible(chart, chart.jointSeries(i)), shown);
      if (shown) {
        lo = std::min(lo, -v.limits.effort_Nm(i));
        hi = std::max(hi, v.limits.effort_Nm(i));
      }
    }
    // The axis fits the shown joints: their limits inside, and not much more.
    QVERIFY(chart.valueAxis()->min() <= lo && chart.valueAxis()->max() >= hi);
    QVERIFY(chart.valueAxis()->max() - chart.valueAxis()->min() < 2.0 * (hi - lo));
    // SPEJBL's two knees share their effort limit: grey. One knee alone: its own colour.
    QCOMPARE(v.limits.effort_Nm(2), v.limits.effort_Nm(9));
    QCOMPARE(chart.upperLimitSeries(2)->pen().color(), chart_style::sharedLimitColour());
    QVERIFY(chart.upperLimitSeries(2)->isVisible() && !chart.upperLimitSeries(9)->isVisible());
    chart.setJointsShown(std::bitset<12>().set(9));
    QCOMPARE(chart.upperLimitSeries(9)->pen().color(), chart_style::jointColour(9));
    QCOMPARE(chart.lowerLimitSeries(9)->pen().color(), chart_style::jointColour(9));
    QVERIFY(chart.upperLimitSeries(9)->isVisible() && chart.lowerLimitSeries(9)->isVisible());
    chart.setJointsShown(std::bitset<12>().set());
    for (int i = 0; i < 12; ++i) QVERIFY(chart.jointSeries(i)->isVisible());
    chart.setJointsShown({});
    for (int i = 0; i < 12; ++i) QVERIFY(!chart.jointSeries(i)->isVisible());
  }

  void theCursorMoves() {
    const GaitViewData& v = test::solvedPaper().view;
    JointChart chart(v, JointQuantity::Position);
    QVERIFY(!chart.cursorSeries()->isVisible());  // hidden until set
    QVERIFY(std::isnan(chart.cursorTime_s()));
    QVERIFY(!markerVisible(chart, chart.cursorSeries()));
    for (double t : {0.0, 0.2, 0.41}) {
      chart.setCursorTime(t);
      QCOMPARE(chart.cursorTime_s(), t);
      QLineSeries* c = chart.cursorSeries();
      QVERIFY(c->isVisible());
      QCOMPARE(c->count(), 2);
      QCOMPARE(c->at(0), QPointF(t, chart.valueAxis()->min()));
      QCOMPARE(c->at(1), QPointF(t, chart.valueAxis()->max()));
      QVERIFY(!markerVisible(chart, c));
    }
    chart.setCursorTime(99.0);  // clamped to T_s
    QCOMPARE(chart.cursorSeries()->at(0).x(), v.step_duration_s);
    // A new value range keeps the cursor spanning it.
    std::bitset<12> one;
    one.set(0);
    chart.setJointsShown(one);
    QCOMPARE(chart.cursorSeries()->at(0).y(), chart.valueAxis()->min());
    QCOMPARE(chart.cursorSeries()->at(1).y(), chart.valueAxis()->max());
    chart.setCursorTime(std::nan(""));
    QVERIFY(!chart.cursorSeries()->isVisible());
  }

  void groundForceChartHoldsTheForceAndTheWeight() {
    const GaitViewData& v = test::solvedPaper().view;
    GroundForceChart chart(v);
    QVERIFY(chart.valueAxis()->titleText().contains(QStringLiteral("(N)")));
    for (int axis : {0, 1, 2}) {
      QLineSeries* s = axis == 2 ? chart.normalForceSeries() : chart.tangentialForceSeries(axis);
      QCOMPARE(s->count(), static_cast<int>(v.t_s.size()));
      for (std::size_t k = 0; k < v.t_s.size(); ++k) {
        QCOMPARE(s->at(static_cast<int>(k)), QPointF(v.t_s[k], v.force_S_N[k](axis)));
      }
    }
    QLineSeries* w = chart.weightSeries();
    QCOMPARE(w->count(), 2);
    QCOMPARE(w->at(0), QPointF(0.0, v.weight_N));
    QCOMPARE(w->at(1), QPointF(v.step_duration_s, v.weight_N));
    QCOMPARE(w->pen().style(), Qt::DashLine);
    QVERIFY(w->name().contains(QString::number(v.weight_N, 'f', 2)));
    QVERIFY(chart.valueAxis()->max() >= v.weight_N);
    chart.setCursorTime(0.3);
    QCOMPARE(chart.cursorSeries()->at(0).x(), 0.3);
  }

  void frictionChartHoldsTheRatioAndMu() {
    const GaitViewData& v = test::solvedPaper().view;
    FrictionChart chart(v);
    QCOMPARE(chart.ratioSeries().size(), std::size_t(1));  // the paper's foot is loaded throughout
    QLineSeries* s = chart.ratioSeries().front();
    QCOMPARE(s->count(), static_cast<int>(v.t_s.size()));
    for (std::size_t k = 0; k < v.t_s.size(); ++k)
      QCOMPARE(s->at(static_cast<int>(k)), QPointF(v.t_s[k], v.frictionRatio(k)));
    QLineSeries* mu = chart.frictionCoefficientSeries();
    QCOMPARE(mu->at(0), QPointF(0.0, v.friction_coefficient));
    QCOMPARE(mu->at(1), QPointF(v.step_duration_s, v.friction_coefficient));
    QCOMPARE(mu->pen().style(), Qt::DashLine);
    QCOMPARE(chart.valueAxis()->min(), 0.0);
    QVERIFY(chart.valueAxis()->max() >= v.friction_coefficient);

    // Unloaded samples split the ratio into runs that skip them.
    GaitViewData u = v;
    u.force_S_N[10].z() = 0.0;
    u.force_S_N[11].z() = -1.0;
    FrictionChart split(u);
    QCOMPARE(split.ratioSeries().size(), std::size_t(2));
    QCOMPARE(split.ratioSeries()[0]->count(), 10);
    QCOMPARE(split.ratioSeries()[1]->count(), static_cast<int>(v.t_s.size()) - 12);
    QCOMPARE(split.ratioSeries()[1]->at(0).x(), v.t_s[12]);
    QVERIFY(markerVisible(split, split.ratioSeries()[0]));
    QVERIFY(!markerVisible(split, split.ratioSeries()[1]));  // one legend entry
  }

  void copViewDrawsTheCopInsideTheSoleToScale() {
    const GaitViewData& v = test::solvedPaper().view;
    const QRectF target(0, 0, 520, 720);
    const CopViewGeometry g = copViewGeometry(v, target);
    QVERIFY(target.contains(g.sole_px));
    QVERIFY(std::abs(g.sole_px.width() / g.sole_px.height() - v.sole_width_m / v.sole_length_m) <
            1e-9);
    QVERIFY(std::abs(g.sole_px.height() - v.sole_length_m * g.px_per_m) < 1e-9);
    // S's corners land on the rectangle's: toe at the top, y to the left.
    QCOMPARE(g.toDevice({0.0, v.sole_width_m / 2}), g.sole_px.topLeft());
    QCOMPARE(g.toDevice({-v.sole_length_m, -v.sole_width_m / 2}), g.sole_px.bottomRight());

    // Paint it; at every CoP sample the path's blue is there, inside the sole rectangle;
    // outside the sole there is none. The cursor's marker (red) sits on its sample.
    QImage image(target.size().toSize(), QImage::Format_ARGB32);
    image.fill(Qt::black);
    const double t_cursor = v.t_s[20];
    {
      QPainter p(&image);
      paintCopView(p, target, v, t_cursor);
    }
    image.save(QStringLiteral(GAITSTUDIO_TEST_OUTPUT_DIR "/cop-view.png"));
    auto isBlue = [](QRgb c) { return qBlue(c) > 150 && qRed(c) < 90 && qGreen(c) < 160; };
    auto isRed = [](QRgb c) { return qRed(c) > 180 && qGreen(c) < 80 && qBlue(c) < 80; };
    auto near = [&](QPointF at, auto pred) {
      for (int dx = -1; dx <= 1; ++dx) {
        for (int dy = -1; dy <= 1; ++dy) {
          if (pred(image.pixel(static_cast<int>(at.x()) + dx, static_cast<int>(at.y()) + dy)))
            return true;
        }
      }
      return false;
    };
    int checked = 0;
    for (std::size_t k = 0; k < v.cop_S_m.size(); ++k) {
      if (k == 20 || !v.cop_S_m[k].allFinite()) continue;
      const QPointF q = g.toDevice(v.cop_S_m[k]);
      QVERIFY(g.sole_px.contains(q));
      // The start, end and cursor markers cover their samples and their neighbours.
      bool covered = false;
      for (std::size_t m : {std::size_t(0), v.cop_S_m.size() - 1, std::size_t(20)}) {
        covered = covered || (q - g.toDevice(v.cop_S_m[m])).manhattanLength() < 20;
      }
      if (covered) continue;
      QVERIFY2(near(q, isBlue), qPrintable(QStringLiteral("sample %1").arg(k)));
      ++checked;
    }
    QVERIFY(checked > 30);
    QVERIFY(near(g.toDevice(v.cop_S_m[20]), isRed));
    int outside_blue = 0, red = 0;
    for (int y = 0; y < image.height(); ++y) {
      for (int x = 0; x < image.width(); ++x) {
        const QRgb c = image.pixel(x, y);
        if (isBlue(c) && !g.sole_px.adjusted(-3, -3, 3, 3).contains(QPointF(x, y))) {
          ++outside_blue;
        }
        red += isRed(c) ? 1 : 0;
      }
    }
    QCOMPARE(outside_blue, 0);
    QVERIFY(red > 20);
    // The background was painted (no black left).
    QCOMPARE(image.pixel(2, 2), qRgb(255, 255, 255));

    // Without a cursor there is no red marker.
    image.fill(Qt::white);
    {
      QPainter p(&image);
      paintCopView(p, target, v);
    }
    QVERIFY(!near(g.toDevice(v.cop_S_m[20]), isRed));

    // Unloaded samples (NaN CoP) are skipped; the margin reads as undefined. The path's
    // vertices avoid them (the next test checks them in SVG); here: it paints.
    GaitViewData u = v;
    for (std::size_t k = 5; k < 9; ++k) u.cop_S_m[k].setConstant(std::nan(""));
    u.min_cop_margin_m = std::nan("");
    image.fill(Qt::white);
    {
      QPainter p(&image);
      paintCopView(p, target, u, u.t_s[6]);  // the cursor on an unloaded sample: no marker
    }
    QVERIFY(!near(g.toDevice(v.cop_S_m[6]), isRed));
    QVERIFY(near(g.toDevice(v.cop_S_m[12]), isBlue));

    // The widget paints the same picture at its size.
    CopView view(v);
    view.resize(400, 560);
    view.setCursorTime(t_cursor);
    QCOMPARE(view.cursorTime_s(), t_cursor);
    const QImage shot = view.grab().toImage();
    const CopViewGeometry gw = copViewGeometry(v, QRectF(0, 0, 400, 560));
    const QPointF qc = gw.toDevice(v.cop_S_m[20]);
    QVERIFY(isRed(shot.pixel(static_cast<int>(qc.x()), static_cast<int>(qc.y()))));
  }

  void sweepChartSortsItsPointsAndReportsClicks() {
    const SweepResult sw = syntheticSweep();
    SweepChart chart(sw);
    QCOMPARE(chart.feasibleGridSeries()->points(),
             (QList<QPointF>{{0.10, 5.0}, {0.15, 5.5}, {0.20, 6.5}}));
    QCOMPARE(chart.infeasibleGridSeries()->points(),
             (QList<QPointF>{{0.25, 9.0}}));  // 0.30 has no J
    QCOMPARE(chart.feasibleRefinementSeries()->points(), (QList<QPointF>{{0.225, 7.2}}));
    QCOMPARE(chart.infeasibleRefinementSeries()->points(), (QList<QPointF>{{0.2375, 8.4}}));
    QCOMPARE(chart.feasibleLine()->points(), chart.feasibleGridSeries()->points());
    QVERIFY(chart.largestFeasibleSpeedSeries() != nullptr);
    QCOMPARE(chart.largestFeasibleSpeedSeries()->at(0).x(), 0.225);
    // Filled against hollow markers.
    QVERIFY(chart.feasibleGridSeries()->color() != chart.infeasibleGridSeries()->color());
    QCOMPARE(chart.infeasibleGridSeries()->color(), QColor(Qt::white));
    QCOMPARE(chart.feasibleGridSeries()->borderColor(),
             chart.infeasibleGridSeries()->borderColor());
    QVERIFY(chart.feasibleRefinementSeries()->markerShape() !=
            chart.feasibleGridSeries()->markerShape());
    QVERIFY(chart.speedAxis()->titleText().contains(QStringLiteral("(m/s)")));
    QVERIFY(chart.costAxis()->titleText().contains(QStringLiteral("(N² m s)")));

    QCOMPARE(chart.indexOf(chart.feasibleGridSeries(), 2), 2);
    QCOMPARE(chart.indexOf(chart.infeasibleGridSeries(), 0), 3);
    QCOMPARE(chart.indexOf(chart.feasibleRefinementSeries(), 0), 5);
    QCOMPARE(chart.indexOf(chart.infeasibleRefinementSeries(), 0), 6);
    QCOMPARE(SweepChart::pointAt(sw, 6).speed_mps, 0.2375);
    QVERIFY_THROWS_EXCEPTION(std::out_of_range, SweepChart::pointAt(sw, 7));

    // A real click on each drawn point, through a chart view (which owns its chart).
    auto* shown = new SweepChart(sw);
    QChartView view(shown);
    view.resize(800, 500);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    QSignalSpy spy(shown, &SweepChart::pointClicked);
    const std::pair<QScatterSeries*, int> expected[] = {{shown->feasibleGridSeries(), 0},
                                                        {shown->feasibleGridSeries(), 1},
                                                        {shown->infeasibleGridSeries(), 3},
                                                        {shown->feasibleRefinementSeries(), 5},
                                                        {shown->infeasibleRefinementSeries(), 6}};
    for (const auto& [series, index] : expected) {
      const SweepPoint& p = SweepChart::pointAt(sw, index);
      const QPointF value(p.speed_mps, p.result.evaluation.cost_J);
      const QPoint at = view.mapFromScene(shown->mapToScene(shown->mapToPosition(value, series)));
      spy.clear();
      QTest::mouseClick(view.viewport(), Qt::LeftButton, {}, at);
      QCOMPARE(spy.count(), 1);
      QCOMPARE(spy.front().front().toInt(), index);
    }
    // A click on empty plot area reports nothing.
    spy.clear();
    QTest::mouseClick(view.viewport(), Qt::LeftButton, {},
                      view.mapFromScene(shown->mapToScene(
                          shown->mapToPosition(QPointF(0.12, 8.5), shown->feasibleGridSeries()))));
    QCOMPARE(spy.count(), 0);
  }

  void oneJointsChartDrawsItsLimitsInItsColourAndSaysHowCloseItComes() {
    const GaitViewData& v = test::solvedPaper().view;
    for (int i : {2, 9}) {
      JointChart c(v, JointQuantity::Velocity, i);
      for (int k = 0; k < 12; ++k) QCOMPARE(c.jointSeries(k) != nullptr, k == i);
      QVERIFY(c.jointSeries(i)->isVisible());
      // The knees share their limit; alone in its chart each is in its own colour.
      QCOMPARE(c.upperLimitSeries(i)->pen().color(), chart_style::jointColour(i));
      QCOMPARE(c.lowerLimitSeries(i)->pen().color(), chart_style::jointColour(i));
      QVERIFY(c.upperLimitSeries(i)->isVisible() && c.lowerLimitSeries(i)->isVisible());
      // The peak against the limit, computed here from the samples.
      double peak = 0;
      for (const Vector12d& qd : v.qd_radps) peak = std::max(peak, std::abs(qd(i)));
      const double limit = v.limits.velocity_radps(i);
      QCOMPARE(JointChart::limitFraction(v, JointQuantity::Velocity, i), peak / limit);
      const QString use = QString("peak %1 rad/s, %2 % of limit")
                              .arg(peak, 0, 'f', 2)
                              .arg(100 * peak / limit, 0, 'f', 0);
      QCOMPARE(JointChart::limitUse(v, JointQuantity::Velocity, i), use);
      QCOMPARE(c.title(),
               QString::fromStdString(v.joint_names[static_cast<std::size_t>(i)]) + " · " + use);
    }
    // q: the closest approach to either end of the range, inside or beyond.
    GaitViewData w = v;
    double lowest = 1e9;
    for (const Vector12d& q : w.q_rad) lowest = std::min(lowest, q(2));
    w.limits.lower_rad(2) = lowest - 0.05;
    w.limits.upper_rad(2) = lowest + 10;
    QCOMPARE(JointChart::limitUse(w, JointQuantity::Position, 2),
             QString("0.050 rad inside lower limit"));
    w.limits.lower_rad(2) = lowest + 0.25;
    QCOMPARE(JointChart::limitUse(w, JointQuantity::Position, 2),
             QString("0.250 rad beyond lower limit"));
    w.limits.effort_Nm(2) = 0;  // no effort limit: nothing to say
    QCOMPARE(JointChart::limitUse(w, JointQuantity::Torque, 2), QString());
    QVERIFY(std::isnan(JointChart::limitFraction(w, JointQuantity::Torque, 2)));
  }

  void tickLabelsNeverDegenerateWithTheSlowServoStudy() {
    // The paper's gait against spejbl-slow-servos.json's limits (every joint speed 4 rad/s),
    // in the centre of a 1366x768 window: no axis label, axis title or chart title of the
    // joint curves or of the per-joint tab is elided.
    const auto slow = PreparedStudy::loadFile(std::string(GAITSTUDIO_RESOURCES_DIR) +
                                              "/studies/spejbl-slow-servos.json");
    const GaitViewData v = GaitViewData::from(*slow, test::solvedPaper().result);
    QCOMPARE(v.limits.velocity_radps(0), 4.0);
    ResultViews rv;
    rv.resize(940, 440);
    rv.setResult(v);
    rv.setCurrentIndex(1);  // the joint curves
    rv.show();
    QVERIFY(QTest::qWaitForWindowExposed(&rv));
    auto elided = [](QChartView* view) {
      QStringList texts, bad;
      for (QGraphicsItem* item : view->scene()->items()) {
        auto* t = qgraphicsitem_cast<QGraphicsTextItem*>(item);
        if (!t || !t->isVisible()) continue;
        const QString s = t->toPlainText();
        texts << s;
        if (s.contains("...") || s.contains(QChar(0x2026))) bad << s;
      }
      return std::pair(texts, bad);
    };
    // Laid out and fitted: no label elided, and the value and time ticks are there (a chart
    // not yet laid out has no labels to elide).
    auto settled = [&](QChartView* view) {
      const auto [texts, bad] = elided(view);
      int numbers = 0;
      for (const QString& l : texts) {
        bool ok = false;
        l.toDouble(&ok);
        numbers += ok;
      }
      return bad.isEmpty() && numbers >= 4;
    };
    // The charts lay out, then space their ticks from the event loop: wait for that.
    for (int k = 0; k < 3; ++k) {
      QTRY_VERIFY2_WITH_TIMEOUT(
          settled(rv.chartView(k)),
          qPrintable(
              QString("chart %1: %2").arg(k).arg(elided(rv.chartView(k)).second.join(" | "))),
          10000);
      const auto [texts, bad] = elided(rv.chartView(k));
      QVERIFY2(texts.size() > 8, qPrintable(texts.join(" | ")));  // the labels are there
    }
    // The 4 rad/s limits are drawn, and the velocity axis has labelled ticks on both sides.
    QCOMPARE(rv.jointChart(1)->upperLimitSeries(0)->at(0).y(), 4.0);
    const auto [velocity_labels, none] = elided(rv.chartView(1));
    int numbers = 0;
    for (const QString& l : velocity_labels) {
      bool ok = false;
      l.toDouble(&ok);
      numbers += ok;
    }
    QVERIFY2(numbers >= 3 + 3, qPrintable(velocity_labels.join(" | ")));  // value and time ticks
    rv.setCurrentWidget(rv.perJointArea());
    QVERIFY(rv.perJointChart(0, 1));
    for (int i = 0; i < 12; ++i) {
      rv.perJointArea()->ensureWidgetVisible(rv.perJointView(i, 0));
      for (int k = 0; k < 3; ++k) {
        QChartView* view = rv.perJointView(i, k);
        QTRY_VERIFY2_WITH_TIMEOUT(settled(view),
                                  qPrintable(QString("joint %1, chart %2: %3")
                                                 .arg(i)
                                                 .arg(k)
                                                 .arg(elided(view).second.join(" | "))),
                                  10000);
      }
    }
  }

  void leftAndRightOfAJointAreToldApart() {
    // Twelve distinct colours; a joint and its mirror (i, 11 − i) share a hue, the stance one
    // dark and the swing one light, clearly apart in lightness.
    QSet<QRgb> colours;
    for (int i = 0; i < 12; ++i) colours.insert(chart_style::jointColour(i).rgb());
    QCOMPARE(colours.size(), 12);
    for (int i = 0; i < 6; ++i) {
      const QColor stance = chart_style::jointColour(i), swing = chart_style::jointColour(11 - i);
      QVERIFY2(swing.lightness() - stance.lightness() >= 30,
               qPrintable(QString("%1 / %2").arg(stance.name(), swing.name())));
      QVERIFY(std::abs(stance.hslHue() - swing.hslHue()) <= 25 ||
              std::abs(stance.hslHue() - swing.hslHue()) >= 335);
    }
  }

  void twoJointsAreShownInTwoClicks() {
    const GaitViewData& v = test::solvedPaper().view;
    ResultViews rv;
    rv.setResult(v);
    const auto choices = rv.jointChoices(2);
    QCOMPARE(choices.size(), 5u);
    const QString knee = QString::fromStdString(v.joint_names[2]);
    QCOMPARE(choices[0].first, "Only " + knee);
    QCOMPARE(choices[1].first, knee + " and " + QString::fromStdString(v.joint_names[9]));
    QCOMPARE(choices[1].second, std::bitset<12>().set(2).set(9));
    QCOMPARE(choices[2].second.count(), 6u);
    QCOMPARE(choices[4].second.count(), 12u);
    // A double-click shows one joint alone (the checklist and every joint chart follow).
    Q_EMIT rv.jointList()->itemDoubleClicked(rv.jointList()->item(3));
    QCOMPARE(rv.jointsShown(), std::bitset<12>().set(3));
    QCOMPARE(rv.jointList()->item(3)->checkState(), Qt::Checked);
    QCOMPARE(rv.jointList()->item(2)->checkState(), Qt::Unchecked);
    QVERIFY(!rv.jointChart(1)->jointSeries(2)->isVisible());
    QVERIFY(rv.jointChart(1)->jointSeries(3)->isVisible());
  }

  void thePerJointTabFollowsTheCursorTheChecklistAndTheReference() {
    const GaitViewData& v = test::solvedPaper().view;
    ResultViews rv;
    rv.resize(940, 600);
    rv.setResult(v);
    QVERIFY(!rv.perJointChart(0, 0));  // built when its tab is first shown
    rv.setTime(0.2);
    rv.setCurrentWidget(rv.perJointArea());
    for (int i = 0; i < 12; ++i) {
      for (int k = 0; k < 3; ++k) {
        JointChart* c = rv.perJointChart(i, k);
        QVERIFY(c);
        QCOMPARE(static_cast<int>(c->quantity()), k);
        QVERIFY(c->jointSeries(i));
        QCOMPARE(c->cursorTime_s(), 0.2);
      }
    }
    rv.setTime(0.3);
    QCOMPARE(rv.perJointChart(7, 2)->cursorTime_s(), 0.3);
    // A click in a per-joint chart moves every cursor (the charts of the other tabs too).
    QSignalSpy moved(&rv, &ResultViews::timeChanged);
    rv.show();
    QVERIFY(QTest::qWaitForWindowExposed(&rv));
    QChartView* view = rv.perJointView(0, 1);
    const QPointF at = rv.perJointChart(0, 1)->mapToPosition(QPointF(0.1, 0.0));
    QTest::mouseClick(view->viewport(), Qt::LeftButton, {}, view->mapFromScene(at));
    QTRY_COMPARE(moved.count(), 1);
    QVERIFY(std::abs(rv.jointChart(0)->cursorTime_s() - 0.1) < 0.01);
    QCOMPARE(rv.perJointChart(11, 0)->cursorTime_s(), rv.jointChart(0)->cursorTime_s());
    // An unchecked joint's row is hidden; checked again, shown.
    std::bitset<12> shown;
    shown.set().reset(4);
    rv.setJointsShown(shown);
    QVERIFY(!rv.perJointView(4, 0)->isVisibleTo(&rv));
    QVERIFY(rv.perJointView(5, 0)->isVisibleTo(&rv));
    rv.setJointsShown(std::bitset<12>().set());
    QVERIFY(rv.perJointView(4, 0)->isVisibleTo(&rv));
    // A pinned reference is overlaid in each row, in that joint's chart only.
    QVERIFY(rv.setReference(v, "run 1"));
    QVERIFY(rv.perJointChart(3, 1)->referenceSeries(3));
    QVERIFY(!rv.perJointChart(3, 1)->referenceSeries(4));
    // A stale result says so in every per-joint title too.
    rv.setStaleNote("stale: edited");
    QVERIFY(rv.perJointChart(3, 1)->title().contains("stale"));
    // A new result: the tab is built again from it, at once while it is shown.
    GaitViewData w = v;
    w.joint_names[0] = "renamed_joint";
    rv.setResult(w);
    QVERIFY(rv.perJointChart(0, 0));
    QVERIFY(rv.perJointChart(0, 0)->title().startsWith("renamed_joint"));
  }
};

QTEST_MAIN(TestCharts)
#include "test_ui_charts.moc"
