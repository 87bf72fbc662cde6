// Run ▸ Simulate in MuJoCo… through the real main window, dialog and worker thread, on the
// offscreen platform: the menu entry follows the shown result (and says why it is off); a
// short simulation of the paper study's solved gait reports progress, shows the verdict, the
// per-joint table and plots with data, moves the time cursor, and exports sim.json, sim.csv
// and the plots; a cancelled simulation leaves the app usable; a simulation is marked as the
// previous result's when another result is shown, and cleared when another study is opened.
// (The 3D playback of the simulation is checked on a real GL context in test_app_gl.)

#include <QtTest>

#include <QAction>
#include <QDir>
#include <QFile>
#include <QLabel>
#include <QLineSeries>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableWidget>

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>

#include "ui/charts/sim_charts.hpp"
#include "ui/widgets/engine_runner.hpp"
#include "ui/widgets/main_window.hpp"
#include "ui/widgets/simulation_dialog.hpp"
#include "widget_support.hpp"

using namespace gs;
using namespace gs::ui;
using namespace gs::ui::test;

namespace {

bool waitIdle(MainWindow& w, int timeout_ms = 120000) {
  return QTest::qWaitFor([&] { return !w.runner()->isRunning(); }, timeout_ms);
}

/// Optimises the window's (paper) study and waits for the result to be shown.
bool solve(MainWindow& w) {
  QSignalSpy done(&w, &MainWindow::runFinished);
  if (!w.startOptimise()) return false;
  if (!done.wait(120000)) return false;
  return waitIdle(w) && w.lastOutcome() != nullptr && !w.lastOutcome()->view.empty();
}

/// Opens Run ▸ Simulate in MuJoCo… as a user does.
SimulationDialog* openDialog(MainWindow& w) {
  QAction* a = w.action("actionSimulate");
  if (!a || !a->isEnabled()) return nullptr;
  a->trigger();
  return w.findChild<SimulationDialog*>();
}

int points(QLineSeries* s) {
  return s ? static_cast<int>(s->count()) : 0;
}

}  // namespace

class TestSimulationDialog : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;

 private Q_SLOTS:
  void initTestCase() {
    QVERIFY(tmp_.isValid());
    isolateSettings(tmp_);
  }

  void theMenuEntryFollowsTheShownResult() {
    MainWindow w(fresh());
    QAction* a = w.action("actionSimulate");
    QVERIFY(a);
    QVERIFY(!a->isEnabled());  // no result yet
    QVERIFY2(a->toolTip().contains(simulationAvailable() ? "no gait" : "no MuJoCo"),
             qPrintable(a->toolTip()));
    QVERIFY(solve(w));
    QCOMPARE(a->isEnabled(), simulationAvailable());
    if (!simulationAvailable())
      QVERIFY2(a->toolTip().contains("GAITSTUDIO_WITH_MUJOCO=OFF"), qPrintable(a->toolTip()));
  }

  // The charts from a made-up trace (no MuJoCo needed): the CoP split where the foot carries
  // no load, the plan unbroken, the fall marked at its time, every line in the run's time.
  void theChartsSplitUnloadedSpansAndMarkTheFall() {
    SimulationResult sim;
    SimulationTrace& tr = sim.trace;
    const int n = 101;
    for (int k = 0; k < n; ++k) {
      const double t = 0.004 * k;  // 0 … 0.4 s
      tr.t_s.push_back(t);
      tr.q_ref_rad.push_back(Vector12d::Constant(0.1));
      tr.q_rad.push_back(Vector12d::Constant(0.1 + 0.01 * t));
      const bool loaded = k < 30 || k > 40;  // unloaded for 0.12 … 0.16 s
      const double nan = std::numeric_limits<double>::quiet_NaN();
      tr.cop_sole_m.emplace_back(loaded ? -0.05 : nan, loaded ? 0.01 : nan);
      tr.cop_planned_m.emplace_back(-0.06, 0.0);
      tr.force_sole_N.emplace_back(0.0, 0.0, loaded ? 20.0 : 0.0);
      tr.force_planned_N.emplace_back(0.0, 0.0, 20.7);
      tr.swing_contact_force_N.push_back(0.0);
    }
    for (int i = 0; i < 12; ++i) tr.joints.push_back(QStringLiteral("j%1").arg(i).toStdString());
    sim.report.fall_time_s = 0.4;
    const double duration = 4 * 0.58;
    SimTrackingChart tracking(sim, duration);
    QCOMPARE(points(tracking.errorSeries(11)), n);
    QVERIFY(std::abs(tracking.errorSeries(3)->points().back().y() - 0.004 * 180 / M_PI) < 1e-9);
    QCOMPARE(tracking.timeAxis()->max(), duration);  // the whole run, not one half step
    QVERIFY(tracking.fallSeries());
    QCOMPARE(tracking.fallSeries()->points().front().x(), 0.4);
    SimCopChart cop(sim, 0, duration, 0.18, 0.11);
    QCOMPARE(static_cast<int>(cop.simulatedSeries().size()), 2);  // before and after the gap
    QCOMPARE(points(cop.simulatedSeries()[0]) + points(cop.simulatedSeries()[1]), n - 11);
    QCOMPARE(points(cop.plannedSeries()), n);
    QCOMPARE(cop.simulatedSeries()[0]->points().front().y(), -50.0);  // mm
    QVERIFY(cop.valueAxis()->min() <= -180.0);                        // the heel edge in view
    SimForceChart force(sim, duration, 20.7);
    QCOMPARE(points(force.simulatedSeries()), n);
    QCOMPARE(points(force.plannedSeries()), n);
    QVERIFY(force.fallSeries());
  }

  void aShortSimulationShowsItsVerdictPlotsAndExports() {
    if (!simulationAvailable()) QSKIP("this build has no MuJoCo (GAITSTUDIO_WITH_MUJOCO=OFF)");
    MainWindow w(fresh());
    QVERIFY(solve(w));
    SimulationDialog* dlg = openDialog(w);
    QVERIFY(dlg);
    QVERIFY(dlg->isVisible());
    QVERIFY(dlg->runButton()->isEnabled());
    QCOMPARE(dlg->verdictLabel()->text(), QStringLiteral("No simulation yet."));
    QVERIFY(!dlg->exportButton()->isEnabled());
    dlg->setSteps(2);
    QSignalSpy ticks(w.runner(), &EngineRunner::simProgress);
    QSignalSpy done(dlg, &SimulationDialog::simulationFinished);
    QTest::mouseClick(dlg->runButton(), Qt::LeftButton);
    QVERIFY(dlg->isRunning());
    QVERIFY(!dlg->runButton()->isEnabled());
    QVERIFY(dlg->cancelButton()->isEnabled());
    QVERIFY(!w.action("actionRun")->isEnabled());  // one run at a time
    QVERIFY(done.wait(120000));
    QVERIFY(waitIdle(w));
    QVERIFY2(ticks.count() > 0, "no progress arrived");
    QVERIFY(dlg->ticksReceived() > 0);
    const SimOutcome* o = dlg->outcome();
    QVERIFY2(o, qPrintable(dlg->statusLabel()->text()));
    const SimulationReport& r = o->sim->report;
    QVERIFY(r.completed);
    QCOMPARE(r.steps_requested, 2);
    // The verdict is the report's: walked all, or fell (with the time) — either is honest.
    const QString verdict = dlg->verdictLabel()->text();
    if (r.walked_all) {
      QCOMPARE(verdict, QStringLiteral("Walked 2 of 2 half steps"));
    } else {
      QVERIFY2(verdict.startsWith("Fell at t = "), qPrintable(verdict));
      QVERIFY(r.fall_time_s.has_value());
    }
    QVERIFY(!dlg->figuresLabel()->text().isEmpty());
    QCOMPARE(dlg->progressBar()->value(), 1000);
    // The per-joint table: the 12 leg joints with their gains and errors.
    QCOMPARE(dlg->jointTable()->rowCount(), 12);
    for (int i = 0; i < 12; ++i) {
      QCOMPARE(dlg->jointTable()->item(i, 0)->text(),
               QString::fromStdString(r.joints[static_cast<std::size_t>(i)].joint));
      QVERIFY(dlg->jointTable()->item(i, 1)->text().toDouble() > 0);  // Kp
    }
    // The plots have data over the simulated time.
    QVERIFY(dlg->trackingChart());
    for (int i = 0; i < 12; ++i) QVERIFY(points(dlg->trackingChart()->errorSeries(i)) > 10);
    for (int axis = 0; axis < 2; ++axis) {
      SimCopChart* c = dlg->copChart(axis);
      QVERIFY(c);
      QVERIFY(points(c->plannedSeries()) > 10);
      int simulated = 0;
      for (QLineSeries* s : c->simulatedSeries()) simulated += points(s);
      QVERIFY(simulated > 10);
    }
    QVERIFY(points(dlg->forceChart()->simulatedSeries()) > 10);
    QVERIFY(points(dlg->forceChart()->plannedSeries()) > 10);
    const double t_last = o->sim->trace.t_s.back();
    QVERIFY(dlg->trackingChart()->errorSeries(0)->points().back().x() == t_last);
    // One time cursor for every plot.
    dlg->setTime(0.25);
    QCOMPARE(dlg->trackingChart()->cursorTime_s(), 0.25);
    QCOMPARE(dlg->copChart(0)->cursorTime_s(), 0.25);
    QCOMPARE(dlg->copChart(1)->cursorTime_s(), 0.25);
    QCOMPARE(dlg->forceChart()->cursorTime_s(), 0.25);
    // Export: sim.json and sim.csv as the CLI writes them, and every plot as PNG and SVG.
    QVERIFY(dlg->exportButton()->isEnabled());
    const QString dir = tmp_.filePath("sim-export");
    const QStringList files = dlg->exportTo(dir);
    QCOMPARE(files.size(), 2 + 2 * static_cast<int>(SimulationDialog::plotNames().size()));
    QStringList expected{"sim.json", "sim.csv"};
    for (const QString& n : SimulationDialog::plotNames()) expected << n + ".png" << n + ".svg";
    for (const QString& n : expected) {
      QVERIFY2(QFileInfo(QDir(dir).filePath(n)).size() > 100, qPrintable(n));
    }
    QFile json(QDir(dir).filePath("sim.json"));
    QVERIFY(json.open(QIODevice::ReadOnly));
    const auto j = nlohmann::json::parse(json.readAll().toStdString());
    QCOMPARE(QString::fromStdString(j.value("format", "")),
             QStringLiteral("gaitstudio.simulation"));
    QFile csv(QDir(dir).filePath("sim.csv"));
    QVERIFY(csv.open(QIODevice::ReadOnly));
    const QList<QByteArray> rows = csv.readAll().trimmed().split('\n');
    QCOMPARE(rows.size(), static_cast<qsizetype>(o->sim->trace.t_s.size() + 1));  // + header
    QVERIFY(folderListing(dir).size() == expected.size());  // nothing else left behind
  }

  void cancelStopsTheSimulationAndLeavesTheAppUsable() {
    if (!simulationAvailable()) QSKIP("this build has no MuJoCo (GAITSTUDIO_WITH_MUJOCO=OFF)");
    MainWindow w(fresh());
    QVERIFY(solve(w));
    SimulationDialog* dlg = openDialog(w);
    QVERIFY(dlg);
    dlg->setSteps(100);  // far longer than the test waits
    QSignalSpy ticks(w.runner(), &EngineRunner::simProgress);
    QSignalSpy done(dlg, &SimulationDialog::simulationFinished);
    QVERIFY(dlg->start());
    QVERIFY(ticks.wait(60000));  // it runs
    QTest::mouseClick(dlg->cancelButton(), Qt::LeftButton);
    QVERIFY(done.wait(60000));
    QVERIFY(waitIdle(w));
    const SimOutcome* o = dlg->outcome();
    QVERIFY(o);
    QVERIFY(!o->sim->report.completed);
    QVERIFY(o->sim->report.simulated_time_s < 100 * w.lastOutcome()->view.step_duration_s);
    QVERIFY2(dlg->verdictLabel()->text().startsWith("Cancelled at t = "),
             qPrintable(dlg->verdictLabel()->text()));
    QVERIFY(!dlg->isRunning());
    QVERIFY(dlg->runButton()->isEnabled());
    QVERIFY(!dlg->cancelButton()->isEnabled());
    // The app goes on: a solve runs to its end, and the simulation can run again.
    QVERIFY(w.action("actionRun")->isEnabled());
    QVERIFY(solve(w));
    dlg->setSteps(1);
    QVERIFY(dlg->start());
    QVERIFY(done.wait(120000));
    QVERIFY(dlg->outcome() && dlg->outcome()->sim->report.completed);
  }

  // Closing the window mid-simulation cancels it and joins the worker first.
  void closingDuringASimulationJoinsTheWorker() {
    if (!simulationAvailable()) QSKIP("this build has no MuJoCo (GAITSTUDIO_WITH_MUJOCO=OFF)");
    auto* w = new MainWindow(fresh());
    QVERIFY(solve(*w));
    SimulationDialog* dlg = openDialog(*w);
    QVERIFY(dlg);
    dlg->setSteps(100);
    QSignalSpy ticks(w->runner(), &EngineRunner::simProgress);
    QVERIFY(dlg->start());
    QVERIFY(ticks.wait(60000));
    QVERIFY(w->runner()->isRunning());
    QVERIFY(w->close());
    QVERIFY(!w->runner()->isRunning());
    delete w;  // no thread left behind (the runner would abort on a running QThread)
  }

  void aSimulationBelongsToItsResult() {
    if (!simulationAvailable()) QSKIP("this build has no MuJoCo (GAITSTUDIO_WITH_MUJOCO=OFF)");
    MainWindow w(fresh());
    QVERIFY(solve(w));
    SimulationDialog* dlg = openDialog(w);
    QVERIFY(dlg);
    dlg->setSteps(1);
    QSignalSpy done(dlg, &SimulationDialog::simulationFinished);
    QVERIFY(dlg->start());
    QVERIFY(done.wait(120000));
    QVERIFY(waitIdle(w));
    QVERIFY(dlg->outcome());
    QVERIFY(!dlg->showsPreviousResult());
    QVERIFY(!dlg->previousLabel()->isVisibleTo(dlg));
    // Another solve is shown: the simulation is the previous result's, and says so.
    QVERIFY(solve(w));
    QVERIFY(dlg->outcome());
    QVERIFY(dlg->showsPreviousResult());
    QVERIFY(dlg->previousLabel()->isVisibleTo(dlg));
    QVERIFY2(dlg->previousLabel()->text().contains("Previous result"),
             qPrintable(dlg->previousLabel()->text()));
    // Simulating again is of the shown result.
    QVERIFY(dlg->start());
    QVERIFY(done.wait(120000));
    QVERIFY(waitIdle(w));
    QVERIFY(!dlg->showsPreviousResult());
    QVERIFY(dlg->outcome()->result.get() == w.lastOutcome()->result.get());
    // Another study: the simulation is cleared, and Run is off until there is a gait.
    const QString other = writeStudy(tmp_.filePath("other.json"), fastStudyJson());
    QVERIFY(w.openStudy(other));
    QVERIFY(!dlg->outcome());
    QVERIFY(!dlg->runButton()->isEnabled());
    QCOMPARE(dlg->verdictLabel()->text(), QStringLiteral("No simulation yet."));
    QVERIFY(!dlg->trackingChart());
  }
};

QTEST_MAIN(TestSimulationDialog)
#include "test_simulation_dialog.moc"
