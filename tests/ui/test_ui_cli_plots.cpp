// gaitstudio-cli … --plots, run as a user would, without a display (QT_QPA_PLATFORM and
// DISPLAY removed from its environment): the plot files of optimize, sweep and map appear
// next to the results and decode; bad input (a bad --metric too) exits 2 writing nothing; a
// plot that cannot be written takes the result files down with it (one all-or-nothing group).

#include <QtTest>

#include <QProcess>
#include <QTemporaryDir>
#include <QXmlStreamReader>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "ui/charts/chart_export.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

struct Run {
  int status = -1;
  QString out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::vector<std::string> namesIn(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

bool wellFormedSvg(const std::string& text) {
  QXmlStreamReader xml(QByteArray::fromStdString(text));
  bool svg = false;
  while (!xml.atEnd()) {
    if (xml.readNext() == QXmlStreamReader::StartElement && !svg)
      svg = xml.name() == QStringLiteral("svg");
  }
  return svg && !xml.hasError();
}

}  // namespace

class TestCliPlots : public QObject {
  Q_OBJECT
  QTemporaryDir scratch_;

  fs::path dir() const { return fs::path(scratch_.path().toStdString()); }

  Run cli(const QStringList& args) {
    QProcess p;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.remove(QStringLiteral("QT_QPA_PLATFORM"));  // the CLI must choose offscreen itself
    env.remove(QStringLiteral("DISPLAY"));
    env.remove(QStringLiteral("WAYLAND_DISPLAY"));
    p.setProcessEnvironment(env);
    p.setWorkingDirectory(scratch_.path());
    p.start(QStringLiteral(GAITSTUDIO_CLI), args);
    if (!p.waitForFinished(300000)) return {};
    return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1,
            QString::fromLocal8Bit(p.readAllStandardOutput()),
            QString::fromLocal8Bit(p.readAllStandardError())};
  }

  json paperStudy() const {
    json j =
        json::parse(slurp(std::string(GAITSTUDIO_RESOURCES_DIR) + "/studies/spejbl-paper.json"));
    j["model"]["urdf"] = GAITSTUDIO_SPEJBL_URDF;
    return j;
  }
  QString writeStudy(const std::string& name, const json& j) const {
    std::ofstream(dir() / name) << j.dump(2);
    return QString::fromStdString((dir() / name).string());
  }

 private Q_SLOTS:
  void initTestCase() { QVERIFY(scratch_.isValid()); }

  void optimizeWritesThePlotsNextToTheResult() {
    const Run r = cli({"optimize", "--out", "res", "--plots", "--quiet"});
    QVERIFY2(r.status == 0, qPrintable(r.err + r.out));
    QCOMPARE(r.err, QString());  // Qt's chatter stays out of the command's output
    std::vector<std::string> expected = gs::ui::plotFileNames();
    expected.push_back("result.json");
    expected.push_back("samples.csv");
    std::sort(expected.begin(), expected.end());
    QCOMPARE(namesIn(dir() / "res"), expected);
    // The command names every file it wrote at its end.
    QVERIFY2(r.out.contains(QString("wrote %1 files to res:").arg(expected.size())),
             qPrintable(r.out));
    for (const std::string& n : expected)
      QVERIFY2(r.out.contains(QString::fromStdString(" " + n)), n.c_str());
    for (const std::string& n : gs::ui::plotFileNames()) {
      const std::string bytes = slurp(dir() / "res" / n);
      if (n.ends_with(".png")) {
        const QImage image = QImage::fromData(QByteArray::fromStdString(bytes), "PNG");
        QVERIFY2(!image.isNull(), n.c_str());
        QCOMPARE(image.size(), n == "plot-cop.png" ? QSize(1040, 1440) : QSize(1920, 1200));
        // Not blank: many colours.
        QSet<QRgb> colours;
        for (int y = 0; y < image.height(); y += 4) {
          for (int x = 0; x < image.width(); x += 4) colours.insert(image.pixel(x, y));
        }
        QVERIFY2(colours.size() > 20, n.c_str());
      } else {
        QVERIFY2(wellFormedSvg(bytes), n.c_str());
      }
    }
    QVERIFY(json::parse(slurp(dir() / "res" / "result.json"))["solution"]["status"] == "converged");
  }

  void sweepWritesItsPlot() {
    json j = paperStudy();
    j["timing"]["samples"] = 30;  // a coarser grid keeps the test short
    const Run r =
        cli({"sweep", "--speeds", "0.28:0.30:0.02", "--refine", "0", "--jobs", "1", "--plots",
             "--quiet", "--out", "sw", "--study", writeStudy("coarse.json", j)});
    QVERIFY2(r.status == 0, qPrintable(r.err + r.out));
    QCOMPARE(r.err, QString());
    for (const std::string& n : gs::ui::sweepPlotFileNames())
      QVERIFY2(fs::exists(dir() / "sw" / n), n.c_str());
    QCOMPARE(
        QImage::fromData(QByteArray::fromStdString(slurp(dir() / "sw" / "plot-sweep.png")), "PNG")
            .size(),
        QSize(1920, 1200));
    QVERIFY(wellFormedSvg(slurp(dir() / "sw" / "plot-sweep.svg")));
    QVERIFY(fs::exists(dir() / "sw" / "sweep.csv"));
    const std::vector<std::string> written = namesIn(dir() / "sw");
    QVERIFY2(r.out.contains(QString("wrote %1 files to sw:").arg(written.size())),
             qPrintable(r.out));
    for (const std::string& n : written)
      QVERIFY2(r.out.contains(QString::fromStdString(" " + n)), n.c_str());
  }

  void mapWritesItsPlots() {
    json j = paperStudy();
    j["timing"]["samples"] = 30;  // a coarser grid keeps the test short
    const QString study = writeStudy("coarse-map.json", j);
    // 2-D, two metrics given as a comma list: heat maps.
    Run r =
        cli({"map", "--vary", "contact.sole_length_m=0.16:0.18:0.02", "--vary",
             "joints.*.velocity_radps=4:5:1", "--jobs", "2", "--plots", "--metric",
             "cost_J_N2ms,max_torque_fraction:r_knee", "--quiet", "--out", "mp", "--study", study});
    QVERIFY2(r.status == 0, qPrintable(r.err + r.out));
    QCOMPARE(r.err, QString());
    const std::vector<std::string> expected = {"map-cost_J_N2ms.png",
                                               "map-cost_J_N2ms.svg",
                                               "map-max_torque_fraction-r_knee.png",
                                               "map-max_torque_fraction-r_knee.svg",
                                               "map.csv",
                                               "map.json"};
    QCOMPARE(namesIn(dir() / "mp"), expected);
    QVERIFY2(r.out.contains(QStringLiteral("wrote 6 files to mp:")), qPrintable(r.out));
    for (const std::string& n : expected) {
      QVERIFY2(r.out.contains(QString::fromStdString(" " + n)), n.c_str());
      if (n.ends_with(".png")) {
        const QImage image = QImage::fromData(QByteArray::fromStdString(slurp(dir() / "mp" / n)));
        QCOMPARE(image.size(), QSize(1920, 1200));
      } else if (n.ends_with(".svg")) {
        QVERIFY2(wellFormedSvg(slurp(dir() / "mp" / n)), n.c_str());
      }
    }
    QVERIFY(slurp(dir() / "mp" / "map-max_torque_fraction-r_knee.svg").find("r_knee") !=
            std::string::npos);
    // 1-D, the default metric: a line chart of J.
    r = cli({"map", "--vary", "contact.sole_length_m=0.16:0.18:0.02", "--jobs", "2", "--plots",
             "--quiet", "--out", "line", "--study", study});
    QVERIFY2(r.status == 0, qPrintable(r.err + r.out));
    QCOMPARE(namesIn(dir() / "line"),
             (std::vector<std::string>{"map-cost_J_N2ms.png", "map-cost_J_N2ms.svg", "map.csv",
                                       "map.json"}));
  }

  void mapHelpNamesPlotsAndTheMetrics() {
    const Run r = cli({"map", "--help"});
    QCOMPARE(r.status, 0);
    for (const char* word :
         {"--plots", "--metric NAME", "map-METRIC.png", "cost_J_N2ms", "largest_feasible_speed_mps",
          "max_torque_fraction[:JOINT]", "min_cop_margin_m"})
      QVERIFY2(r.out.contains(QLatin1String(word)), word);
  }

  void aBadMetricExitsTwoAndWritesNothing() {
    struct Bad {
      QStringList args;
      QString expect;
    };
    const QList<Bad> runs = {
        {{"--plots", "--metric", "energy"}, "--metric: metric 'energy' is not one of"},
        {{"--plots", "--metric", "cost_J_N2ms,max_torque_fraction:r_kne"}, "no joint 'r_kne'"},
        {{"--plots", "--metric", "largest_feasible_speed_mps"}, "without --max-speed"},
        {{"--metric", "cost_J_N2ms"}, "--plots"},
        // A shard's part holds its slice only: its plots are the merged map's.
        {{"--plots", "--shard", "0/2"}, "--plots with --shard"},
        {{"--plots", "--emit-slurm", "2"}, "--plots with --emit-slurm"},
    };
    for (const Bad& b : runs) {
      const QStringList args =
          QStringList{"map", "--vary", "contact.sole_length_m=0.16:0.18:0.02", "--out", "badmap"} +
          b.args;
      const Run r = cli(args);
      QVERIFY2(r.status == 2, qPrintable(args.join(' ') + ": " + r.err));
      QCOMPARE(r.err.count(QLatin1Char('\n')), 1);
      QVERIFY2(r.err.contains(b.expect), qPrintable(r.err));
      QVERIFY(!fs::exists(dir() / "badmap"));
    }
  }

  void aMapPlotThatCannotBeWrittenTakesTheMapWithIt() {
    json j = paperStudy();
    j["timing"]["samples"] = 30;
    fs::create_directories(dir() / "mblocked" / "map-cost_J_N2ms.svg");
    std::ofstream(dir() / "mblocked" / "map.csv") << "earlier map";
    const Run r = cli({"map", "--vary", "contact.sole_length_m=0.18", "--plots", "--quiet", "--out",
                       "mblocked", "--study", writeStudy("coarse-one.json", j)});
    QCOMPARE(r.status, 2);
    QVERIFY2(r.err.contains(QStringLiteral("map-cost_J_N2ms.svg")), qPrintable(r.err));
    QCOMPARE(namesIn(dir() / "mblocked"),
             (std::vector<std::string>{"map-cost_J_N2ms.svg", "map.csv"}));
    QCOMPARE(slurp(dir() / "mblocked" / "map.csv"), std::string("earlier map"));
  }

  void badInputExitsTwoAndWritesNothing() {
    fs::create_directories(dir() / "keep");
    std::ofstream(dir() / "keep" / "result.json") << "earlier result";
    json j = paperStudy();
    j["contact"]["friction_coefficient"] = -0.7;
    const QString bad = writeStudy("bad.json", j);
    const QList<QStringList> runs = {
        {"optimize", "--plots", "--out", "keep", "--study", bad},
        {"sweep", "--speeds", "0.2:0.3:0.1", "--plots", "--out", "keep", "--study", bad},
        {"optimize", "--plots", "--out", "new", "--study", bad},
        {"optimize", "--plots", "--out", "new", "--bogus"},
    };
    for (const QStringList& args : runs) {
      const Run r = cli(args);
      QVERIFY2(r.status == 2, qPrintable(args.join(' ') + ": " + r.err));
      QCOMPARE(r.err.count(QLatin1Char('\n')), 1);
      if (args.contains(bad))
        QVERIFY2(r.err.contains(QStringLiteral("$.contact.friction_coefficient")),
                 qPrintable(r.err));
      QCOMPARE(namesIn(dir() / "keep"), std::vector<std::string>{"result.json"});
      QCOMPARE(slurp(dir() / "keep" / "result.json"), std::string("earlier result"));
      QVERIFY(!fs::exists(dir() / "new"));
    }
  }

  void aPlotThatCannotBeWrittenTakesTheResultWithIt() {
    // plot-cop.svg is a folder: the group is refused before any file is replaced, so the
    // earlier result.json stays and no plot appears.
    fs::create_directories(dir() / "blocked" / "plot-cop.svg");
    std::ofstream(dir() / "blocked" / "result.json") << "earlier result";
    const Run r = cli({"optimize", "--plots", "--quiet", "--out", "blocked"});
    QCOMPARE(r.status, 2);
    QVERIFY2(r.err.contains(QStringLiteral("plot-cop.svg")), qPrintable(r.err));
    QCOMPARE(namesIn(dir() / "blocked"), (std::vector<std::string>{"plot-cop.svg", "result.json"}));
    QCOMPARE(slurp(dir() / "blocked" / "result.json"), std::string("earlier result"));
  }
};

QTEST_GUILESS_MAIN(TestCliPlots)
#include "test_ui_cli_plots.moc"
