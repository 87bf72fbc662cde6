// Exports: a PNG decodes at its stated size and is not blank, an SVG is well-formed XML with
// the series as path data, a PDF is a PDF; a failed export names the path and leaves no
// file; writePlots writes the whole set or nothing. The files land in test-output/ for a look.

#include <QtTest>

#include <QXmlStreamReader>
#include <QtCharts/QChartView>

#include <filesystem>
#include <fstream>

#include "ui/charts/chart_export.hpp"
#include "ui/charts/cop_view.hpp"
#include "ui/charts/ground_charts.hpp"
#include "ui/charts/joint_chart.hpp"
#include "ui/charts/sweep_chart.hpp"
#include "ui_fixtures.hpp"

using namespace gs;
using namespace gs::ui;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Distinct colours and the share of non-white pixels.
std::pair<int, double> inkOf(const QImage& image) {
  QSet<QRgb> colours;
  qint64 ink = 0;
  for (int y = 0; y < image.height(); y += 2) {
    for (int x = 0; x < image.width(); x += 2) {
      const QRgb c = image.pixel(x, y);
      colours.insert(c);
      ink += c != qRgb(255, 255, 255) ? 1 : 0;
    }
  }
  return {static_cast<int>(colours.size()),
          double(ink) / (double(image.width() / 2) * (image.height() / 2))};
}

struct SvgStats {
  bool well_formed = false;
  QString error;
  int lines = 0;  ///< <path> and <polyline> elements
  /// Every vertex of the lines, by the stroke colour of their group, in the SVG's coordinates
  /// (the groups' translations applied).
  QHash<QString, QList<QPointF>> vertices;
  int verticesOf(const QColor& c) const {
    return static_cast<int>(vertices.value(c.name()).size());
  }
};

/// Parses the SVG that QSvgGenerator writes: <g> groups carry stroke and a translation
/// (transform="matrix(1,0,0,1,dx,dy)"); lines are <polyline points="x,y …"> or <path d="M… L…">.
SvgStats parseSvg(const QByteArray& bytes) {
  SvgStats s;
  QXmlStreamReader xml(bytes);
  struct Group {
    QString stroke;
    QPointF offset;
  };
  QList<Group> groups{Group{}};
  bool root = false;
  auto numbers = [](const QString& text) {
    QList<double> out;
    QString cur;
    for (QChar c : text + QLatin1Char(' ')) {
      if (c.isDigit() || c == QLatin1Char('.') || c == QLatin1Char('-') || c == QLatin1Char('e')) {
        cur += c;
      } else if (!cur.isEmpty()) {
        out.append(cur.toDouble());
        cur.clear();
      }
    }
    return out;
  };
  while (!xml.atEnd()) {
    const auto token = xml.readNext();
    if (token == QXmlStreamReader::EndElement && xml.name() == QStringLiteral("g"))
      groups.removeLast();
    if (token != QXmlStreamReader::StartElement) continue;
    if (!root) {
      root = true;
      if (xml.name() != QStringLiteral("svg")) {
        s.error = QStringLiteral("root is not <svg>");
        return s;
      }
    }
    const auto a = xml.attributes();
    if (xml.name() == QStringLiteral("g")) {
      Group g = groups.last();
      if (a.hasAttribute(QStringLiteral("stroke")))
        g.stroke = a.value(QStringLiteral("stroke")).toString();
      const QString t = a.value(QStringLiteral("transform")).toString();
      if (t.startsWith(QStringLiteral("matrix("))) {
        const QList<double> m = numbers(t.mid(7));
        if (m.size() == 6) g.offset = QPointF(m[4], m[5]);  // Qt Charts' groups only translate
      }
      groups.append(g);
      continue;
    }
    QList<double> xy;
    if (xml.name() == QStringLiteral("polyline"))
      xy = numbers(a.value(QStringLiteral("points")).toString());
    else if (xml.name() == QStringLiteral("path"))
      xy = numbers(a.value(QStringLiteral("d")).toString());
    else
      continue;
    ++s.lines;
    const QString stroke = a.hasAttribute(QStringLiteral("stroke"))
                               ? a.value(QStringLiteral("stroke")).toString()
                               : groups.last().stroke;
    for (qsizetype i = 0; i + 1 < xy.size(); i += 2)
      s.vertices[stroke].append(QPointF(xy[i], xy[i + 1]) + groups.last().offset);
  }
  s.well_formed = !xml.hasError() && root;
  if (xml.hasError()) s.error = xml.errorString();
  return s;
}

bool containsNear(const QList<QPointF>& points, QPointF p, double tol) {
  return std::any_of(points.begin(), points.end(),
                     [&](const QPointF& q) { return (q - p).manhattanLength() < tol; });
}

QString outputDir() {
  const QString dir = QStringLiteral(GAITSTUDIO_TEST_OUTPUT_DIR);
  fs::create_directories(dir.toStdString());
  return dir;
}

}  // namespace

class TestChartExport : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void formatFromSuffix() {
    QCOMPARE(exportFormatFromPath("a/b.png"), ExportFormat::Png);
    QCOMPARE(exportFormatFromPath("b.SVG"), ExportFormat::Svg);
    QCOMPARE(exportFormatFromPath("c.Pdf"), ExportFormat::Pdf);
    try {
      (void)exportFormatFromPath("plots/chart.jpg");
      QFAIL("no exception");
    } catch (const std::invalid_argument& e) {
      QVERIFY(QString::fromUtf8(e.what()).contains(QStringLiteral("plots/chart.jpg")));
    }
  }

  void pngDecodesAtItsSizeAndIsNotBlank() {
    const GaitViewData& v = test::solvedPaper().view;
    JointChart chart(v, JointQuantity::Torque);
    ExportOptions o;
    o.size_px = QSize(800, 500);
    o.png_scale = 1.5;
    const QByteArray png = renderChart(chart, ExportFormat::Png, o);
    QVERIFY(png.startsWith("\x89PNG\r\n\x1a\n"));
    const QImage image = QImage::fromData(png, "PNG");
    QVERIFY(!image.isNull());
    QCOMPARE(image.size(), QSize(1200, 750));
    const auto [colours, ink] = inkOf(image);
    QVERIFY2(colours > 20, qPrintable(QString::number(colours)));
    QVERIFY2(ink > 0.03 && ink < 0.6, qPrintable(QString::number(ink)));
    // Every joint's colour is somewhere in the picture (its line was drawn).
    for (int i = 0; i < 12; ++i) {
      const QRgb want = chart_style::jointColour(i).rgb();
      bool found = false;
      for (int y = 0; y < image.height() && !found; ++y) {
        for (int x = 0; x < image.width() && !found; ++x) found = image.pixel(x, y) == want;
      }
      QVERIFY2(found,
               qPrintable(QString::fromStdString(v.joint_names[static_cast<std::size_t>(i)])));
    }
    // The chart is the caller's again, sceneless, and renders the same a second time.
    QVERIFY(chart.scene() == nullptr);
    QCOMPARE(QImage::fromData(renderChart(chart, ExportFormat::Png, o), "PNG"), image);
  }

  void aChartOnShowIsExportedAndGivenBack() {
    const GaitViewData& v = test::solvedPaper().view;
    auto* chart = new GroundForceChart(v);
    QChartView view(chart);  // owns the chart
    view.resize(500, 300);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    const QSizeF shown = chart->size();
    QGraphicsScene* scene = chart->scene();
    ExportOptions o;
    o.size_px = QSize(900, 500);
    o.png_scale = 1.0;
    const QImage image = QImage::fromData(renderChart(*chart, ExportFormat::Png, o), "PNG");
    QCOMPARE(image.size(), QSize(900, 500));
    QVERIFY(inkOf(image).first > 10);
    QCOMPARE(chart->scene(), scene);
    QCOMPARE(chart->size(), shown);
    // The same picture as a chart laid out on its own at that size.
    GroundForceChart alone(v);
    QCOMPARE(QImage::fromData(renderChart(alone, ExportFormat::Png, o), "PNG"), image);
  }

  void svgIsXmlWithTheSeriesAsPaths() {
    const GaitViewData& v = test::solvedPaper().view;
    JointChart chart(v, JointQuantity::Position);
    std::bitset<12> two;
    two.set(2).set(9);
    chart.setJointsShown(two);
    const SvgStats s = parseSvg(renderChart(chart, ExportFormat::Svg));
    QVERIFY2(s.well_formed, qPrintable(s.error));
    QVERIFY(s.lines > 10);
    // Each shown joint's samples are vertices of lines in its colour, where the chart maps
    // them (the chart keeps the export's geometry); a hidden joint's colour is not drawn.
    for (int i : {2, 9}) {
      const QList<QPointF> drawn = s.vertices.value(chart_style::jointColour(i).name());
      QVERIFY2(drawn.size() >= static_cast<int>(v.t_s.size()),
               qPrintable(QString::number(drawn.size())));
      for (std::size_t k = 0; k < v.t_s.size(); ++k) {
        const QPointF at =
            chart.mapToPosition(QPointF(v.t_s[k], v.q_rad[k](i)), chart.jointSeries(i));
        QVERIFY2(containsNear(drawn, at, 0.05),
                 qPrintable(QStringLiteral("joint %1 sample %2").arg(i).arg(k)));
      }
    }
    QCOMPARE(s.verticesOf(chart_style::jointColour(0)), 0);

    // The CoP view: the path's vertices are the CoP samples mapped by its geometry.
    const ExportOptions o;
    const SvgStats cop = parseSvg(renderCopView(v, 0.2, ExportFormat::Svg, o));
    QVERIFY2(cop.well_formed, qPrintable(cop.error));
    const CopViewGeometry g = copViewGeometry(v, QRectF(QPointF(0, 0), QSizeF(o.size_px)));
    const QList<QPointF> path = cop.vertices.value(QStringLiteral("#1f77b4"));
    for (const Eigen::Vector2d& c : v.cop_S_m) {
      if (c.allFinite()) QVERIFY(containsNear(path, g.toDevice(c), 0.05));
    }
    // An unloaded sample is no vertex: the path skips it.
    GaitViewData u = v;
    u.cop_S_m[7].setConstant(std::nan(""));
    const QList<QPointF> split = parseSvg(renderCopView(u, 0.2, ExportFormat::Svg, o))
                                     .vertices.value(QStringLiteral("#1f77b4"));
    QVERIFY(!containsNear(split, g.toDevice(v.cop_S_m[7]), 0.05));
    QVERIFY(containsNear(split, g.toDevice(v.cop_S_m[8]), 0.05));
  }

  void pdfIsAPdf() {
    const GaitViewData& v = test::solvedPaper().view;
    GroundForceChart chart(v);
    const QByteArray pdf = renderChart(chart, ExportFormat::Pdf);
    QVERIFY(pdf.startsWith("%PDF-"));
    QVERIFY(pdf.trimmed().endsWith("%%EOF"));
    QVERIFY(pdf.size() > 2000);
    const QByteArray cop = renderCopView(v, std::nan(""), ExportFormat::Pdf);
    QVERIFY(cop.startsWith("%PDF-"));
  }

  void exportWritesTheFileItsSuffixNames() {
    const GaitViewData& v = test::solvedPaper().view;
    const fs::path dir = fs::path(outputDir().toStdString()) / "export";
    fs::remove_all(dir);
    fs::create_directories(dir);
    FrictionChart chart(v);
    chart.setCursorTime(0.29);
    for (const char* name : {"friction.png", "friction.svg", "friction.pdf"})
      exportChart(chart, (dir / name).string());
    exportCopView(v, 0.29, (dir / "cop.pdf").string());
    QCOMPARE(QImage((dir / "friction.png").c_str()).size(), QSize(1920, 1200));
    QVERIFY(parseSvg(QByteArray::fromStdString(slurp(dir / "friction.svg"))).well_formed);
    QCOMPARE(slurp(dir / "friction.pdf").substr(0, 5), std::string("%PDF-"));
    QCOMPARE(slurp(dir / "cop.pdf").substr(0, 5), std::string("%PDF-"));
    // Nothing else (no temporaries).
    QCOMPARE(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 4);
  }

  void aFailedExportNamesThePathAndLeavesNoFile() {
    const GaitViewData& v = test::solvedPaper().view;
    const fs::path dir = fs::path(outputDir().toStdString()) / "export-fail";
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "a-file") << "x";
    JointChart chart(v, JointQuantity::Position);
    // (The tests may run as root, for whom a read-only folder is writable: a missing folder
    // and a folder that is a file are refused for everyone.)
    for (const fs::path& path :
         {dir / "missing" / "q.png", dir / "a-file" / "q.svg", dir / "is-a-folder.pdf"}) {
      if (path.filename() == "is-a-folder.pdf") fs::create_directories(path);
      try {
        exportChart(chart, path.string());
        QFAIL(qPrintable(QString::fromStdString(path.string())));
      } catch (const std::runtime_error& e) {
        QVERIFY2(QString::fromUtf8(e.what()).contains(QString::fromStdString(path.string())),
                 e.what());
      }
      try {
        exportCopView(v, 0.1, path.string());
        QFAIL(qPrintable(QString::fromStdString(path.string())));
      } catch (const std::runtime_error& e) {
        QVERIFY2(QString::fromUtf8(e.what()).contains(QString::fromStdString(path.string())),
                 e.what());
      }
    }
    QVERIFY(!fs::exists(dir / "missing"));
    std::vector<std::string> left;
    for (const auto& e : fs::directory_iterator(dir)) left.push_back(e.path().filename().string());
    std::sort(left.begin(), left.end());
    QCOMPARE(left, (std::vector<std::string>{"a-file", "is-a-folder.pdf"}));
    QVERIFY(fs::is_empty(dir / "is-a-folder.pdf"));
    // A size that cannot be drawn is refused before anything is written.
    ExportOptions o;
    o.size_px = QSize(0, 100);
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, renderChart(chart, ExportFormat::Png, o));
  }

  void writePlotsWritesTheWholeSetOrNothing() {
    const GaitViewData& v = test::solvedPaper().view;
    const fs::path dir = fs::path(outputDir().toStdString()) / "plots";
    fs::remove_all(dir);
    writePlots(v, dir.string());  // creates the folder
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    std::vector<std::string> expected = plotFileNames();
    std::sort(expected.begin(), expected.end());
    QCOMPARE(names, expected);
    QCOMPARE(expected.size(), std::size_t(12));
    for (const std::string& n : plotFileNames()) {
      const QByteArray bytes = QByteArray::fromStdString(slurp(dir / n));
      if (n.ends_with(".png")) {
        const QImage image = QImage::fromData(bytes, "PNG");
        QVERIFY2(!image.isNull(), n.c_str());
        QVERIFY2(inkOf(image).first > 10, n.c_str());
      } else {
        const SvgStats s = parseSvg(bytes);
        QVERIFY2(s.well_formed, n.c_str());
        // The figure's main line (joint 0 or the force, ratio or CoP, all that blue).
        QVERIFY2(s.verticesOf(QColor("#1f77b4")) >= static_cast<int>(v.t_s.size()), n.c_str());
      }
    }

    // One target that cannot be replaced (a folder): the group is refused, naming it, and
    // no other file of the set is written.
    const fs::path blocked = fs::path(outputDir().toStdString()) / "plots-blocked";
    fs::remove_all(blocked);
    fs::create_directories(blocked / "plot-cop.svg");
    try {
      writePlots(v, blocked.string());
      QFAIL("no exception");
    } catch (const std::runtime_error& e) {
      QVERIFY2(QString::fromUtf8(e.what()).contains(
                   QString::fromStdString((blocked / "plot-cop.svg").string())),
               e.what());
    }
    QCOMPARE(std::distance(fs::directory_iterator(blocked), fs::directory_iterator()), 1);
    // A folder below a file cannot be made: refused, naming it.
    std::ofstream(blocked / "file") << "x";
    QVERIFY_THROWS_EXCEPTION(std::runtime_error,
                             writePlots(v, (blocked / "file" / "sub").string()));
    QCOMPARE(std::distance(fs::directory_iterator(blocked), fs::directory_iterator()), 2);
  }

  void sweepPlots() {
    SweepResult sw;
    for (int i = 0; i < 4; ++i) {
      SweepPoint p;
      p.speed_mps = 0.1 + 0.05 * i;
      p.feasible = i < 3;
      p.result.evaluation.step.t_s = {0.0};
      p.result.evaluation.cost_J = 5.0 + i * i;
      sw.points.push_back(p);
    }
    sw.largest_feasible_speed_mps = 0.2;
    const fs::path dir = fs::path(outputDir().toStdString()) / "sweep-plots";
    fs::remove_all(dir);
    writeSweepPlots(sw, dir.string());
    const QImage image((dir / "plot-sweep.png").c_str());
    QCOMPARE(image.size(), QSize(1920, 1200));
    QVERIFY(inkOf(image).first > 10);
    QVERIFY(parseSvg(QByteArray::fromStdString(slurp(dir / "plot-sweep.svg"))).well_formed);
    QCOMPARE(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);
  }
};

QTEST_MAIN(TestChartExport)
#include "test_ui_chart_export.moc"
