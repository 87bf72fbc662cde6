// The map chart (issue #16): its data from a hand-written map.json (a 2 x 3 grid with one
// infeasible and one not-posed point), the metrics and their refusals, the feasibility
// boundary, the point under a position (for hover and click), and the pictures: the PNG's
// size, a feasible cell in its colour-bar colour, hatched cells unlike it, a 1-D chart.

#include <QtTest>

#include <QDir>
#include <QSignalSpy>
#include <QSvgRenderer>

#include <nlohmann/json.hpp>

#include <cmath>
#include <set>

#include "ui/charts/map_chart.hpp"

using namespace gs::ui;
using json = nlohmann::json;

namespace {

/// One point of a map.json: its grid index, feasibility and J (no J: not posed).
json point(int i, int j, bool feasible, double J, double knee_fraction) {
  json p = {{"index", {i, j}},
            {"values", {0.16 + 0.02 * i, 3.0 + j}},
            {"feasible", feasible},
            {"limiting_families", json::array()}};
  if (std::isnan(J)) {
    p["status"] = "not posed";
    p["error"] = "contact.sole_length_m=0.16 joints.*.velocity_radps=5: out of range";
    return p;
  }
  p["status"] = feasible ? "converged" : "evaluation limit";
  p["solution"] = {{"status", p["status"]}, {"cost_J", J}, {"half_step_length_m", 0.1 + 0.01 * j}};
  p["summary"] = {{"min_cop_margin_m", 0.02 - 0.001 * i}};
  p["joints"] = {{"r_knee", {{"max_torque_fraction", knee_fraction}, {"max_rate_fraction", 0.5}}},
                 {"l_hip", {{"max_torque_fraction", 0.6}, {"max_rate_fraction", 0.9}}}};
  return p;
}

/// A 2 x 3 map: sole length across (0.16, 0.18), every joint's velocity limit up (3, 4, 5).
/// Point k = i + 2 j. (1, 0) is infeasible, (0, 2) not posed.
json smallMap() {
  json m = {{"format", "gaitstudio.map"},
            {"version", 1},
            {"joints", {"r_knee", "l_hip"}},
            {"axes",
             {{{"key", "contact.sole_length_m"}, {"values", {0.16, 0.18}}},
              {{"key", "joints.*.velocity_radps"}, {"values", {3.0, 4.0, 5.0}}}}}};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // In the file's order, the first axis fastest.
  m["points"] = {point(0, 0, true, 7.0, 0.5), point(1, 0, false, 9.0, 0.95),
                 point(0, 1, true, 6.5, 0.7), point(1, 1, true, 6.2, 0.8),
                 point(0, 2, false, nan, 0),  point(1, 2, true, 5.5, 0.4)};
  return m;
}

std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

QImage png(const QByteArray& bytes) {
  return QImage::fromData(bytes, "PNG");
}

/// The colours in a square of side 2r around `at` (device pixels).
std::set<QRgb> coloursAround(const QImage& image, QPoint at, int r) {
  std::set<QRgb> c;
  for (int y = at.y() - r; y <= at.y() + r; ++y) {
    for (int x = at.x() - r; x <= at.x() + r; ++x) c.insert(image.pixel(x, y) & 0xffffffu);
  }
  return c;
}

}  // namespace

class TestMapChart : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void theDataHoldsTheFilesValuesAndFlags() {
    const MapChartData d = mapChartData(smallMap(), "cost_J_N2ms");
    QCOMPARE(d.axes.size(), std::size_t(2));
    QCOMPARE(d.columns(), 2);
    QCOMPARE(d.rows(), 3);
    QCOMPARE(d.axes[0].title, QStringLiteral("sole length (m)"));
    QCOMPARE(d.axes[1].title, QStringLiteral("velocity limit, all joints (rad/s)"));
    QCOMPARE(d.metric_label, QStringLiteral("J (N² m s)"));
    QCOMPARE(d.points.size(), std::size_t(6));
    const std::vector<double> J = {7.0, 9.0, 6.5, 6.2, NAN, 5.5};
    const std::vector<bool> feasible = {true, false, true, true, false, true};
    for (int k = 0; k < 6; ++k) {
      const MapChartPoint& p = d.points[static_cast<std::size_t>(k)];
      if (std::isnan(J[static_cast<std::size_t>(k)]))
        QVERIFY2(std::isnan(p.value), qPrintable(QString::number(k)));
      else
        QCOMPARE(p.value, J[static_cast<std::size_t>(k)]);
      QCOMPARE(p.feasible, bool(feasible[static_cast<std::size_t>(k)]));
      QCOMPARE(p.state, k == 4 ? MapPointState::NotPosed : MapPointState::Solved);
      QCOMPARE(d.drawnFeasible(k), bool(feasible[static_cast<std::size_t>(k)]));
    }
    QCOMPARE(d.points[1].status, QStringLiteral("evaluation limit"));
    QCOMPARE(d.pointIndex(1, 2), 5);

    // The points are placed by their index, not by their order in the file.
    json shuffled = smallMap();
    std::swap(shuffled["points"][0], shuffled["points"][5]);
    QCOMPARE(mapChartData(shuffled, "cost_J_N2ms").points[5].value, 5.5);

    // The other metrics.
    const MapChartData torque = mapChartData(smallMap(), "max_torque_fraction");
    QCOMPARE(torque.points[0].value, 0.6);   // l_hip's 0.6 over r_knee's 0.5
    QCOMPARE(torque.points[1].value, 0.95);  // r_knee's
    QVERIFY(torque.metric_label.contains(QStringLiteral("(–)")));
    QCOMPARE(mapChartData(smallMap(), "max_torque_fraction:r_knee").points[0].value, 0.5);
    QCOMPARE(mapChartData(smallMap(), "max_rate_fraction:l_hip").points[3].value, 0.9);
    QCOMPARE(mapChartData(smallMap(), "half_step_length_m").points[5].value, 0.12);
    QCOMPARE(mapChartData(smallMap(), "min_cop_margin_m").points[1].value, 0.019);
    QVERIFY(std::isnan(mapChartData(smallMap(), "min_cop_margin_m").points[4].value));
  }

  void theLargestFeasibleSpeedIsFeasibleWhereTheSweepFoundOne() {
    json m = smallMap();
    QVERIFY(refusal([&] {
              mapChartData(m, "largest_feasible_speed_mps");
            }).find("without --max-speed") != std::string::npos);
    m["max_speed"] = {{"speeds_mps", {0.1, 0.2}}, {"refine_steps", 3}, {"refine_points", 1}};
    const std::vector<json> speeds = {0.41, nullptr, 0.45, 0.5, json(), 0.47};
    for (std::size_t k = 0; k < 6; ++k) {
      if (k == 4) continue;  // not posed: no sweep
      m["points"][k]["largest_feasible_speed_mps"] = speeds[k];
      m["points"][k]["smallest_infeasible_speed_mps"] = k == 2 ? json() : json(0.6);
      m["points"][k]["speed_sweep_solves"] = 5;
    }
    m["points"][3]["feasible"] = false;  // infeasible at its own speed, feasible at others
    const MapChartData d = mapChartData(m, "largest_feasible_speed_mps");
    QCOMPARE(d.metric_label, QStringLiteral("largest feasible speed (m/s)"));
    QCOMPARE(d.points[0].value, 0.41);
    QVERIFY(d.drawnFeasible(3));
    QVERIFY(!d.points[1].feasible);
    QCOMPARE(d.points[1].state, MapPointState::Solved);  // swept, none found: infeasible
    QCOMPARE(d.points[4].state, MapPointState::NotPosed);
    // Feasible at the top of the speed grid: the value is a lower bound.
    QVERIFY(d.points[2].lower_bound);
    QVERIFY(!d.points[0].lower_bound && !d.points[1].lower_bound);
    const QByteArray svg = renderMapChart(d, ExportFormat::Svg);
    QVERIFY(svg.contains("≥ 0.4500"));
    QVERIFY(svg.contains("may be higher"));
    QVERIFY(svg.contains("no feasible speed found"));
  }

  void aBadMetricOrFileIsRefusedInWords() {
    const std::string unknown = refusal([] { mapChartData(smallMap(), "energy"); });
    QVERIFY2(
        unknown.find("metric 'energy' is not one of cost_J_N2ms, largest_feasible_speed_mps") !=
            std::string::npos,
        unknown.c_str());
    QVERIFY2(unknown.find("max_torque_fraction:<joint>") != std::string::npos, unknown.c_str());
    const std::string joint = refusal([] { mapChartData(smallMap(), "max_torque_fraction:x"); });
    QVERIFY2(joint.find("no joint 'x'") != std::string::npos &&
                 joint.find("r_knee, l_hip") != std::string::npos,
             joint.c_str());
    QVERIFY(refusal([] { mapChartData(smallMap(), "cost_J_N2ms:r_knee"); }).find("not one of") !=
            std::string::npos);
    QVERIFY(refusal([] {
              mapChartData(json{{"format", "gaitstudio.sweep"}}, "cost_J_N2ms");
            }).find("not a map file") != std::string::npos);
    json short_map = smallMap();
    short_map["points"].erase(5);
    QVERIFY(refusal([&] { mapChartData(short_map, "cost_J_N2ms"); }).find("5 points") !=
            std::string::npos);
    QCOMPARE(refusal([] { checkMapMetric("max_rate_fraction:r_knee", {"r_knee"}, false); }),
             std::string("(accepted)"));
  }

  void axisTitlesCarryTheirUnits() {
    QCOMPARE(mapAxisTitle("timing.step_duration_s"), QStringLiteral("step duration T_s (s)"));
    QCOMPARE(mapAxisTitle("joints.r_knee.effort_Nm"), QStringLiteral("effort limit, r_knee (N m)"));
    QCOMPARE(mapAxisTitle("joints.*.lower_rad"), QStringLiteral("lower limit, all joints (rad)"));
    QCOMPARE(mapAxisTitle("joints.*.stall_torque_Nm"),
             QStringLiteral("stall torque, all joints (N m)"));
    QCOMPARE(mapAxisTitle("joints.r_knee.gear_ratio"), QStringLiteral("gear ratio, r_knee (–)"));
    QCOMPARE(mapAxisTitle("model.payloads.backpack.mass_kg"),
             QStringLiteral("payload 'backpack' (kg)"));
    QCOMPARE(mapAxisTitle("model.feet.r_sole.length_m"),
             QStringLiteral("model.feet.r_sole.length (m)"));
    QCOMPARE(mapAxisTitle("solver.max_evaluations"), QStringLiteral("solver.max_evaluations"));
    QCOMPARE(mapPlotStem("max_torque_fraction:r_knee"),
             std::string("map-max_torque_fraction-r_knee"));
    QCOMPARE(mapPlotStem("cost_J_N2ms"), std::string("map-cost_J_N2ms"));
  }

  void theBoundaryRunsBetweenFeasibleAndInfeasibleCells() {
    // Cell (1, 0) is infeasible, its neighbours (0, 0) and (1, 1) feasible; the not-posed
    // (0, 2) borders no infeasible cell and makes no boundary.
    const MapChartData d = mapChartData(smallMap(), "cost_J_N2ms");
    const std::vector<MapEdge> expected = {{1, 0, 1, 1}, {1, 1, 2, 1}};
    QCOMPARE(feasibilityBoundary(d), expected);
    // All feasible: none.
    MapChartData all = d;
    for (MapChartPoint& p : all.points) p = {1.0, true, MapPointState::Solved, {}};
    QVERIFY(feasibilityBoundary(all).empty());
    // Along a 1-D map: a vertical edge between the settings.
    MapChartData line =
        pendingMapChartData({{"speed.imposed_mps", {}, {0.2, 0.3, 0.4}}}, "cost_J_N2ms");
    line.points = {{5.0, true, MapPointState::Solved, {}},
                   {6.0, true, MapPointState::Solved, {}},
                   {9.0, false, MapPointState::Solved, {}}};
    QCOMPARE(feasibilityBoundary(line), (std::vector<MapEdge>{{2, 0, 2, 1}}));
  }

  void theCellUnderAPositionIsItsPoint() {
    const MapChartData d = mapChartData(smallMap(), "cost_J_N2ms");
    const QRectF target(0, 0, 960, 600);
    const MapChartGeometry g = mapChartGeometry(d, target);
    QVERIFY(g.two_d);
    QVERIFY(g.plot_px.width() > 400 && g.plot_px.height() > 300);
    QVERIFY(!g.plot_px.intersects(g.colour_bar_px));
    for (int j = 0; j < 3; ++j) {
      for (int i = 0; i < 2; ++i) {
        const QRectF cell = g.cellRect(i, j);
        QCOMPARE(g.pointAt(cell.center(), d), std::optional<int>(i + 2 * j));
        // Near its corners too.
        QCOMPARE(g.pointAt(cell.topLeft() + QPointF(2, 2), d), std::optional<int>(i + 2 * j));
        QCOMPARE(g.pointAt(cell.bottomRight() - QPointF(2, 2), d), std::optional<int>(i + 2 * j));
      }
    }
    // Row 0 is at the bottom.
    QVERIFY(g.cellRect(0, 0).top() > g.cellRect(0, 2).top());
    QCOMPARE(g.pointAt(QPointF(2, 2), d), std::nullopt);
    QCOMPARE(g.pointAt(g.colour_bar_px.center(), d), std::nullopt);
    QCOMPARE(g.pointAt(g.plot_px.bottomLeft() + QPointF(10, 10), d), std::nullopt);

    // The widget: the same mapping, and a click on a cell emits its point.
    MapChart w;
    w.resize(960, 600);
    w.setData(d);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QCOMPARE(w.pointAt(g.cellRect(1, 2).center().toPoint()), std::optional<int>(5));
    QCOMPARE(w.pointAt(QPoint(3, 3)), std::nullopt);
    QSignalSpy clicked(&w, &MapChart::pointClicked);
    QTest::mouseClick(&w, Qt::LeftButton, {}, g.cellRect(0, 1).center().toPoint());
    QCOMPARE(clicked.count(), 1);
    QCOMPARE(clicked.front().front().toInt(), 2);
    QTest::mouseClick(&w, Qt::LeftButton, {}, QPoint(3, 3));
    QCOMPARE(clicked.count(), 1);
    // Hovering: the point's figures in the tooltip.
    QSignalSpy hovered(&w, &MapChart::pointHovered);
    QTest::mouseMove(&w, g.cellRect(1, 0).center().toPoint());
    QCOMPARE(hovered.count(), 1);
    QCOMPARE(hovered.back().front().toInt(), 1);
    QCOMPARE(w.toolTip(), QStringLiteral("sole length (m): 0.18\n"
                                         "velocity limit, all joints (rad/s): 3\n"
                                         "J (N² m s): 9\n"
                                         "evaluation limit, infeasible"));
    QCOMPARE(describeMapPoint(d, 4).split(QLatin1Char('\n')).mid(2),
             (QStringList{QStringLiteral("J (N² m s): none"), QStringLiteral("not posed")}));
    // Filled live: a point set later is drawn with it.
    w.setPoint(4, {6.1, true, MapPointState::Solved, QStringLiteral("converged")});
    QVERIFY(w.data().drawnFeasible(4));
    QVERIFY_THROWS_EXCEPTION(std::out_of_range, w.setPoint(6, {}));

    // A small widget: the layout fits inside it, and the mapping holds.
    w.resize(480, 300);
    const MapChartGeometry small = mapChartGeometry(w.data(), QRectF(0, 0, 480, 300));
    QVERIFY(QRectF(0, 0, 480, 300).contains(small.plot_px));
    QVERIFY(QRectF(0, 0, 480, 300).contains(small.colour_bar_px));
    QVERIFY(small.plot_px.width() > 150 && small.plot_px.height() > 100);
    for (int k = 0; k < 6; ++k)
      QCOMPARE(w.pointAt(small.cellRect(k % 2, k / 2).center().toPoint()), std::optional<int>(k));
    QDir().mkpath(GAITSTUDIO_TEST_OUTPUT_DIR);
    QVERIFY(w.grab().save(
        QDir(GAITSTUDIO_TEST_OUTPUT_DIR).filePath(QStringLiteral("map-chart-widget-480x300.png"))));
  }

  void thePictureShowsColoursAndHatching() {
    const MapChartData d = mapChartData(smallMap(), "cost_J_N2ms");
    const QByteArray bytes = renderMapChart(d, ExportFormat::Png);
    const QImage image = png(bytes);
    QCOMPARE(image.size(), QSize(1920, 1200));
    QDir().mkpath(GAITSTUDIO_TEST_OUTPUT_DIR);
    QFile out(QDir(GAITSTUDIO_TEST_OUTPUT_DIR).filePath(QStringLiteral("map-chart-2x3.png")));
    QVERIFY(out.open(QIODevice::WriteOnly));
    out.write(bytes);
    out.close();

    const MapChartGeometry g = mapChartGeometry(d, QRectF(0, 0, 960, 600));
    // Away from the value printed at the centre and the boundary on the edges.
    auto sampleAt = [&](int i, int j) {
      const QRectF c = g.cellRect(i, j);
      return (QPointF(c.left() + 0.25 * c.width(), c.top() + 0.3 * c.height()) * 2).toPoint();
    };
    // (0, 0): J = 7, the top of the feasible range [5.5, 7]: the colour bar's top colour.
    const std::set<QRgb> feasible = coloursAround(image, sampleAt(0, 0), 6);
    QCOMPARE(feasible.size(), std::size_t(1));
    QCOMPARE(QColor(*feasible.begin()), viridis(1.0));
    // (1, 2): J = 5.5, the bottom.
    QCOMPARE(QColor(image.pixel(sampleAt(1, 2))), viridis(0.0));
    // The infeasible and the not-posed cells: hatched (several colours), none the feasible one.
    for (const auto& [i, j] : {std::pair{1, 0}, std::pair{0, 2}}) {
      const std::set<QRgb> hatched = coloursAround(image, sampleAt(i, j), 12);
      QVERIFY2(hatched.size() >= 2, qPrintable(QStringLiteral("cell %1,%2").arg(i).arg(j)));
      QVERIFY(!hatched.count(*feasible.begin()));
    }
    // The two kinds of hatching differ.
    QVERIFY(coloursAround(image, sampleAt(1, 0), 12) != coloursAround(image, sampleAt(0, 2), 12));
    // The boundary's colour on the edge between (0, 0) and (1, 0).
    const QRectF edge = g.cellRect(1, 0);
    const QColor on_edge(image.pixel((QPointF(edge.left(), edge.center().y() + 20) * 2).toPoint()));
    QVERIFY2(on_edge.red() > 180 && on_edge.green() < 80 && on_edge.blue() < 100,
             qPrintable(on_edge.name()));

    // The SVG: well formed, the labels as text, and drawn back it shows the same cells
    // (the hatching is lines, not a pattern brush an SVG cannot hold).
    const QByteArray svg = renderMapChart(d, ExportFormat::Svg);
    QVERIFY(svg.startsWith("<?xml"));
    QSvgRenderer drawn(svg);
    QVERIFY(drawn.isValid());
    QImage back(1920, 1200, QImage::Format_ARGB32);
    back.fill(Qt::white);
    {
      QPainter painter(&back);
      drawn.render(&painter, QRectF(0, 0, 1920, 1200));
    }
    QCOMPARE(QColor(back.pixel(sampleAt(0, 0))).name(), viridis(1.0).name());
    QVERIFY(coloursAround(back, sampleAt(1, 0), 12).size() >= 2);
    QVERIFY(coloursAround(back, sampleAt(0, 2), 12).size() >= 2);
    QVERIFY(svg.contains("sole length (m)"));
    QVERIFY(svg.contains("J (N² m s)"));
    QVERIFY(svg.contains("infeasible"));
  }

  void aLargeGridThinsItsLabels() {
    // 40 x 25 cells: too narrow for every label and for the values inside the cells.
    std::vector<double> x, y;
    for (int i = 0; i < 40; ++i) x.push_back(1000 + i);
    for (int j = 0; j < 25; ++j) y.push_back(0.5 + 0.02 * j);
    MapChartData d = pendingMapChartData(
        {{"timing.samples", {}, x}, {"contact.sole_length_m", {}, y}}, "cost_J_N2ms");
    for (int j = 0; j < 25; ++j) {
      for (int i = 0; i < 40; ++i) {
        const bool feasible = i + j < 40;
        d.points[static_cast<std::size_t>(d.pointIndex(i, j))] = {
            5.0 + 0.1 * i + 0.2 * j,
            feasible,
            (i * j) % 17 == 3 ? MapPointState::NotPosed : MapPointState::Solved,
            {}};
      }
    }
    d.points[10].state = MapPointState::Pending;
    const QByteArray svg = renderMapChart(d, ExportFormat::Svg);
    int x_labels = 0, y_labels = 0;
    for (double v : x) x_labels += svg.contains(">" + QByteArray::number(v) + "<") ? 1 : 0;
    for (double v : y) y_labels += svg.contains(">" + QByteArray::number(v, 'f', 2) + "<") ? 1 : 0;
    QVERIFY2(x_labels >= 5 && x_labels < 40, qPrintable(QString::number(x_labels)));
    QVERIFY2(y_labels >= 5 && y_labels < 25, qPrintable(QString::number(y_labels)));
    QVERIFY(svg.contains(">1000<"));  // the first is always labelled
    QVERIFY(svg.contains(">0.50<"));  // with the decimals of the whole grid
    QVERIFY(svg.contains("not solved yet"));
    QVERIFY(!svg.contains(">5.000<"));  // no values in cells this small
    const QByteArray bytes = renderMapChart(d, ExportFormat::Png);
    QDir().mkpath(GAITSTUDIO_TEST_OUTPUT_DIR);
    QFile out(QDir(GAITSTUDIO_TEST_OUTPUT_DIR).filePath(QStringLiteral("map-chart-40x25.png")));
    QVERIFY(out.open(QIODevice::WriteOnly));
    out.write(bytes);
  }

  void aOneDimensionalMapIsALineChart() {
    json m = smallMap();
    m["axes"].erase(1);
    m["points"] = {point(0, 0, true, 7.0, 0.5), point(1, 0, false, 9.0, 0.9),
                   point(2, 0, true, 6.0, 0.5), point(3, 0, false, NAN, 0)};
    // json::array: a braced single json is a copy under clang, an array under GCC.
    for (json& p : m["points"]) p["index"] = json::array({p["index"][0]});
    m["axes"][0]["values"] = {0.16, 0.18, 0.20, 0.22};
    const MapChartData d = mapChartData(m, "cost_J_N2ms");
    QCOMPARE(d.rows(), 1);
    QCOMPARE(feasibilityBoundary(d), (std::vector<MapEdge>{{1, 0, 1, 1}, {2, 0, 2, 1}}));
    const MapChartGeometry g = mapChartGeometry(d, QRectF(0, 0, 960, 600));
    QVERIFY(!g.two_d);
    for (int i = 0; i < 4; ++i) {
      const QPointF at = g.pointPosition(d.axes[0].values[static_cast<std::size_t>(i)],
                                         0.5 * (g.value_lo + g.value_hi));
      QVERIFY(g.plot_px.contains(at));
      QCOMPARE(g.pointAt(at + QPointF(3, 40), d), std::optional<int>(i));
    }
    QCOMPARE(g.pointAt(QPointF(1, 1), d), std::nullopt);
    // J = 7 and 9 are inside the value axis.
    QVERIFY(g.value_lo < 6.0 && g.value_hi > 9.0);
    const QByteArray bytes = renderMapChart(d, ExportFormat::Png);
    QDir().mkpath(GAITSTUDIO_TEST_OUTPUT_DIR);
    QFile out(QDir(GAITSTUDIO_TEST_OUTPUT_DIR).filePath(QStringLiteral("map-chart-1d.png")));
    QVERIFY(out.open(QIODevice::WriteOnly));
    out.write(bytes);
    const QImage image = png(bytes);
    QCOMPARE(image.size(), QSize(1920, 1200));
    // The feasible point's marker is filled in the line's colour, the infeasible one hollow.
    const QPoint filled = (g.pointPosition(0.16, 7.0) * 2).toPoint(),
                 hollow = (g.pointPosition(0.18, 9.0) * 2).toPoint();
    QCOMPARE(QColor(image.pixel(filled)), QColor("#1f77b4"));
    QCOMPARE(QColor(image.pixel(hollow)), QColor(Qt::white));
  }
};

QTEST_MAIN(TestMapChart)
#include "test_ui_map_chart.moc"
