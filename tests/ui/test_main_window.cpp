// The main window through its real widgets and worker thread, on the offscreen platform:
// open, edit (valid and invalid, with the messages and the Run state), undo/redo, run a fast
// study to completion, cancel, close during a run, save and reload, recent files and
// settings, drag-and-drop, the sweep dialog, exports, and every bad-input dialog.

#include <QtTest>

#include <QAbstractButton>
#include <QAction>
#include <QCheckBox>
#include <QDialogButtonBox>
#include <QDir>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QLabel>
#include <QLineEdit>
#include <QMimeData>
#include <QPushButton>
#include <QShortcut>
#include <QStatusBar>
#include <QTableWidget>
#include <QTextBrowser>
#include <QUndoStack>

#include <algorithm>
#include <bitset>
#include <cmath>
#include <fstream>
#include <limits>

#include <QChartView>
#include <QImage>
#include <QLineSeries>
#include <QListWidget>
#include <QLogValueAxis>
#include <QScatterSeries>
#include <QXmlStreamReader>
#include "io/study.hpp"
#include "model/biped.hpp"
#include "run/result.hpp"
#include "run/study_defaults.hpp"
#include "run/sweep_file.hpp"

#include "run/map_file.hpp"
#include "ui/charts/cop_view.hpp"
#include "ui/charts/ground_charts.hpp"
#include "ui/charts/joint_chart.hpp"
#include "ui/charts/map_chart.hpp"
#include "ui/charts/sweep_chart.hpp"
#include "ui/charts/time_chart_view.hpp"
#include "ui/widgets/design_study_dialog.hpp"
#include "ui/widgets/engine_runner.hpp"
#include "ui/widgets/main_window.hpp"
#include "ui/widgets/progress_panel.hpp"
#include "ui/widgets/result_views.hpp"
#include "ui/widgets/run_history.hpp"
#include "ui/widgets/study_document.hpp"
#include "ui/widgets/study_editor.hpp"
#include "ui/widgets/sweep_dialog.hpp"
#include "ui/widgets/trajectory_export_dialog.hpp"
#include "widget_support.hpp"

using namespace gs;
using namespace gs::ui;
using namespace gs::ui::test;

namespace {

bool waitForRun(MainWindow& w, QSignalSpy& spy, int timeout_ms = 120000) {
  if (spy.count() == 0 && !spy.wait(timeout_ms)) return false;
  return QTest::qWaitFor([&] { return !w.runner()->isRunning(); }, 10000);
}

/// Time this thread has spent runnable but waiting for a CPU, in ms (the second field of
/// /proc/thread-self/schedstat, in ns); 0 where the kernel does not report it.
double runQueueWaitMs() {
  std::ifstream in("/proc/thread-self/schedstat");
  double run_ns = 0, wait_ns = 0;
  if (!(in >> run_ns >> wait_ns)) return 0.0;
  return wait_ns / 1e6;
}

}  // namespace

class TestMainWindow : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;

 private Q_SLOTS:
  void initTestCase() {
    QVERIFY(tmp_.isValid());
    isolateSettings(tmp_);
  }

  void opensWithThePaperStudy() {
    MainWindow w(fresh());
    w.show();
    QCOMPARE(QFileInfo(w.document()->path()).fileName(), QStringLiteral("spejbl-paper.json"));
    QVERIFY(w.windowTitle().contains("spejbl-paper.json"));
    QCOMPARE(w.editor()->field("$.timing.step_duration_s")->text(), QStringLiteral("0.58"));
    QCOMPARE(w.editor()->field("$.contact.friction_coefficient")->text(), QStringLiteral("0.7"));
    QCOMPARE(w.editor()->jointTable()->rowCount(), 12);
    QVERIFY(w.action("actionRun")->isEnabled());
    QVERIFY(!w.action("actionCancel")->isEnabled());
    QVERIFY(!w.action("actionExportCsv")->isEnabled());  // nothing to export yet
  }

  void fieldsValidateAsTypedAndUndo() {
    MainWindow w(fresh());
    w.show();
    StudyEditor* ed = w.editor();
    QLineEdit* mu = ed->field("$.contact.friction_coefficient");
    typeInto(mu, "-0.7");
    QVERIFY(ed->messageLabel("$.contact.friction_coefficient")->isVisibleTo(ed));
    // In words (issue #15's "Friction μ must be ≥ 0; you typed −0.7"; μ = 0 is refused too), the key in the tooltip.
    const QString mu_message = ed->messageLabel("$.contact.friction_coefficient")->text();
    QVERIFY2(mu_message.contains("Friction μ must be > 0 and ≤ 10; you typed −0.7"),
             qPrintable(mu_message));
    QVERIFY(!mu_message.contains("$."));
    QCOMPARE(ed->messageLabel("$.contact.friction_coefficient")->toolTip(),
             QStringLiteral("$.contact.friction_coefficient"));
    QVERIFY(!w.action("actionRun")->isEnabled());
    // The status bar says why Run is off; Ctrl+R (or Run) says so again and goes there.
    QVERIFY(w.runBlockedLabel()->isVisible());
    QVERIFY2(w.runBlockedLabel()->text().contains("Friction μ must be"),
             qPrintable(w.runBlockedLabel()->text()));
    QVERIFY(!w.startOptimise());
    QVERIFY2(w.statusBar()->currentMessage().startsWith("Cannot optimise: Friction μ must be"),
             qPrintable(w.statusBar()->currentMessage()));
    w.statusBar()->clearMessage();
    auto* run_off = w.findChild<QShortcut*>("runOffShortcut");
    QVERIFY(run_off && run_off->isEnabled());
    Q_EMIT run_off->activated();
    QVERIFY(w.statusBar()->currentMessage().startsWith("Cannot optimise: Friction μ"));
    Q_EMIT w.runBlockedLabel()->linkActivated("field");
    QVERIFY(!w.action("actionSave")->isEnabled());
    QCOMPARE(w.document()->study().problem.contact.friction_coefficient,
             0.7);  // refused: unchanged
    typeInto(mu, "abc");
    QVERIFY(
        ed->messageLabel("$.contact.friction_coefficient")->text().contains("not a finite number"));
    QVERIFY(!w.action("actionRun")->isEnabled());
    typeInto(mu, "0.5");
    QVERIFY(!ed->messageLabel("$.contact.friction_coefficient")->isVisibleTo(ed));
    QVERIFY(w.action("actionRun")->isEnabled());
    QVERIFY(!w.runBlockedLabel()->isVisible());
    QVERIFY(!w.findChild<QShortcut*>("runOffShortcut")->isEnabled());
    QCOMPARE(w.document()->study().problem.contact.friction_coefficient, 0.5);
    QCOMPARE(w.document()->undoStack()->undoText(), QStringLiteral("Edit Friction μ"));
    QVERIFY(w.document()->isModified());
    QVERIFY(w.isWindowModified());
    // T_s ≤ 0 and an integer field given a fraction.
    typeInto(ed->field("$.timing.step_duration_s"), "0");
    QVERIFY2(ed->messageLabel("$.timing.step_duration_s")
                 ->text()
                 .startsWith("T_s must be ≥ 0.01 and ≤ 100; you typed 0"),
             qPrintable(ed->messageLabel("$.timing.step_duration_s")->text()));
    typeInto(ed->field("$.timing.step_duration_s"), "0.58");
    typeInto(ed->field("$.timing.samples"), "2.5");
    QVERIFY(ed->messageLabel("$.timing.samples")->text().contains("whole number"));
    typeInto(ed->field("$.timing.samples"), "50");
    QVERIFY(ed->isValid());
    // An integer beyond int's range, and a negative row count, are refused with the key (the
    // study keeps the last value typed that was valid: keystrokes are edits).
    const QString rows = "$.solver.subproblem_rows";
    typeInto(ed->field(rows), "3000000000");
    QVERIFY2(ed->messageLabel(rows)->text().contains("out of range"),
             qPrintable(ed->messageLabel(rows)->text()));
    QVERIFY(w.document()->study().solver.subproblem_rows <= kMaxSubproblemRows);
    typeInto(ed->field(rows), "-5");
    QVERIFY2(
        ed->messageLabel(rows)->text().contains("Subproblem rows must be a whole number from 0 to"),
        qPrintable(ed->messageLabel(rows)->text()));
    QVERIFY(w.document()->study().solver.subproblem_rows >= 0);
    typeInto(ed->field(rows), "250");
    QVERIFY(ed->isValid());
    QCOMPARE(w.document()->study().solver.subproblem_rows, 250);
    typeInto(ed->field(rows), "0");
    // Undo the μ edit (typing "0.5" was one undo step), then redo it.
    w.action("actionUndo")->trigger();
    QCOMPARE(w.document()->study().problem.contact.friction_coefficient, 0.7);
    QCOMPARE(mu->text(), QStringLiteral("0.7"));
    w.action("actionRedo")->trigger();
    QCOMPARE(w.document()->study().problem.contact.friction_coefficient, 0.5);
    QCOMPARE(mu->text(), QStringLiteral("0.5"));
    // The imposed speed: off by default, on with a value.
    QVERIFY(!ed->field("$.speed.imposed_mps")->isEnabled());
    ed->imposedSpeedCheck()->setChecked(true);
    QCOMPARE(w.document()->study().problem.imposed_speed_mps, 0.3);
    typeInto(ed->field("$.speed.imposed_mps"), "-1");
    QVERIFY(!ed->isValid());
    ed->imposedSpeedCheck()->setChecked(false);
    QVERIFY(ed->isValid());
    QCOMPARE(w.document()->study().problem.imposed_speed_mps, 0.0);
  }

  void jointOverridesAreHighlightedAndReset() {
    MainWindow w(fresh());
    QTableWidget* t = w.editor()->jointTable();
    const std::string joint = w.document()->prepared().chain().joints()[3].name;
    const double urdf_velocity = w.document()->prepared().chain().joints()[3].limits.velocity_radps;
    QCOMPARE(t->item(3, 2)->text().toDouble(), urdf_velocity);
    QVERIFY(!t->item(3, 2)->font().bold());
    t->item(3, 2)->setText("4");
    QVERIFY(w.document()->study().joints.count(joint));
    QCOMPARE(*w.document()->study().joints.at(joint).velocity_radps, 4.0);
    QVERIFY(t->item(3, 2)->font().bold());
    t->item(3, 2)->setText("-1");  // refused: velocity limits are positive
    QVERIFY(!w.editor()->isValid());
    QVERIFY(!w.action("actionRun")->isEnabled());
    QVERIFY2(w.editor()->errors().begin().value().startsWith(QString::fromStdString(joint) +
                                                             " velocity limit"),
             qPrintable(w.editor()->errors().begin().value()));
    QCOMPARE(*w.document()->study().joints.at(joint).velocity_radps, 4.0);
    auto* reset = qobject_cast<QAbstractButton*>(t->cellWidget(3, 4));
    QVERIFY(reset);
    QCOMPARE(reset->objectName(), QString::fromStdString("reset_" + joint));
    reset->click();
    QVERIFY(!w.document()->study().joints.count(joint));
    QVERIFY(w.editor()->isValid());
    QCOMPARE(t->item(3, 2)->text().toDouble(), urdf_velocity);
    QVERIFY(!t->item(3, 2)->font().bold());
    // lower above upper is refused with the joint named
    const double upper = t->item(3, 1)->text().toDouble();
    t->item(3, 0)->setText(QString::number(upper + 0.5));
    QVERIFY(!w.editor()->isValid());
  }

  void runsAFastStudyThroughTheWorkerWithTheUiResponsive() {
    // The paper's study by NLopt's SLSQP: about 80 iterations, long enough (0.6 s) for a
    // hundred timer gaps; the own SQP's 70 ms give about 14, the 20-sample study two or three.
    json paper = paperStudyJson();
    paper["solver"]["algorithm"] = "slsqp";
    const QString study = writeStudy(tmp_.filePath("paper-latency.json"), paper);
    MainWindow w(fresh(study));
    w.show();
    // The window's first layout and paint come before the measurement, not inside it.
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QTest::qWait(100);
    QSignalSpy done(&w, &MainWindow::runFinished);
    // Event-loop latency: a 5 ms timer's gaps while the solve runs on the worker thread. A gap
    // is counted less the time the GUI thread was runnable but waiting for a CPU (the kernel's
    // run-queue wait, /proc/thread-self/schedstat): on an overloaded machine (ctest -j2 beside
    // a build on 2 cores) that wait is the scheduler's, not the app's; what is left is the GUI
    // thread's own work, and any time it was blocked (on a lock the worker holds, say).
    std::vector<double> gaps_ms, wall_gaps_ms;
    QElapsedTimer clock;
    QTimer tick;
    tick.setInterval(5);
    qint64 last = -1;
    double last_wait_ms = 0;
    connect(&tick, &QTimer::timeout, this, [&] {
      const qint64 now = clock.nsecsElapsed();
      const double wait_ms = runQueueWaitMs();
      if (last >= 0) {
        const double wall = (now - last) / 1e6;
        wall_gaps_ms.push_back(wall);
        gaps_ms.push_back(std::max(0.0, wall - (wait_ms - last_wait_ms)));
      }
      last = now;
      last_wait_ms = wait_ms;
    });
    clock.start();
    tick.start();
    // Only the solve: the result views are rebuilt when it ends (measured separately below).
    connect(&w, &MainWindow::runFinished, &tick, &QTimer::stop);
    QVERIFY(w.startOptimise());
    QVERIFY(w.runner()->isRunning());
    QVERIFY(!w.action("actionRun")->isEnabled());
    QVERIFY(w.action("actionCancel")->isEnabled());
    QVERIFY(waitForRun(w, done));
    tick.stop();
    const SolveOutcome* o = w.lastOutcome();
    QVERIFY(o);
    QCOMPARE(o->result->status, SolveStatus::Converged);
    QCOMPARE(w.progressPanel()->iterationsShown(),
             o->result->iterations);  // one progress point per iteration
    QVERIFY(w.resultViews()->summary()->toPlainText().contains(
        QString::number(o->view.cost_J, 'g', 7)));
    QVERIFY(w.action("actionExportCsv")->isEnabled());
    QVERIFY(w.action("actionRun")->isEnabled());
    QVERIFY2(gaps_ms.size() >= 20,
             qPrintable(QStringLiteral("only %1 timer gaps").arg(gaps_ms.size())));
    std::sort(gaps_ms.begin(), gaps_ms.end());
    const double p99 = gaps_ms[static_cast<std::size_t>(0.99 * (gaps_ms.size() - 1))];
    const double worst = gaps_ms.back();
    std::sort(wall_gaps_ms.begin(), wall_gaps_ms.end());
    qInfo(
        "event-loop gaps during the solve (5 ms timer): %zu samples, p99 %.1f ms, max %.1f ms less "
        "run-queue waits; "
        "wall clock p99 %.1f ms, max %.1f ms",
        gaps_ms.size(), p99, worst,
        wall_gaps_ms[static_cast<std::size_t>(0.99 * (wall_gaps_ms.size() - 1))],
        wall_gaps_ms.back());
#ifndef GAITSTUDIO_SANITIZER_BUILD
    // The target (issue #4): under 50 ms. Sanitizer builds run everything several times
    // slower, so there the figure is only recorded.
    QVERIFY2(p99 < 50.0, qPrintable(QStringLiteral("p99 gap %1 ms").arg(p99)));
#endif
    QElapsedTimer rebuild;
    rebuild.start();
    w.showOutcome(*o);
    qInfo("showing a result (summary, 5 charts, CoP view) took %lld ms",
          static_cast<long long>(rebuild.elapsed()));
  }

  // An entry made invalid while a run is going: when the run ends, Run stays off, the status
  // bar says why and Ctrl+R says it again and goes to the entry (stop 22's fix).
  void anEntryRefusedDuringARunKeepsRunOffWhenItEnds() {
    MainWindow w(fresh(writeStudy(tmp_.filePath("refused-during-run.json"), fastStudyJson())));
    w.show();
    QSignalSpy done(&w, &MainWindow::runFinished);
    QVERIFY(w.startOptimise());
    auto* run_off = w.findChild<QShortcut*>("runOffShortcut");
    QVERIFY(run_off);
    QVERIFY(!run_off->isEnabled());  // running: Ctrl+R is the run's, not "why is Run off"
    typeInto(w.editor()->field("$.contact.friction_coefficient"), "-1");
    QVERIFY(!w.editor()->isValid());
    QVERIFY(w.runner()->isRunning());  // typed during the run (the solve takes far longer)
    QVERIFY(waitForRun(w, done));
    QVERIFY(!w.action("actionRun")->isEnabled());
    QVERIFY(run_off->isEnabled());
    QVERIFY(w.runBlockedLabel()->isVisibleTo(&w));
    QVERIFY2(w.runBlockedLabel()->text().contains("Friction μ must be"),
             qPrintable(w.runBlockedLabel()->text()));
    w.statusBar()->clearMessage();
    Q_EMIT run_off->activated();
    QVERIFY2(w.statusBar()->currentMessage().startsWith("Cannot optimise: Friction μ"),
             qPrintable(w.statusBar()->currentMessage()));
    QVERIFY(!w.startOptimise());
  }

  void cancelStopsTheWorkerAndTheAppStaysUsable() {
    const QString study = writeStudy(tmp_.filePath("paper.json"), paperStudyJson());
    MainWindow w(fresh(study));
    QSignalSpy progress(w.runner(), &EngineRunner::solveProgress);
    QSignalSpy done(&w, &MainWindow::runFinished);
    QVERIFY(w.startOptimise());
    QVERIFY(progress.wait(30000));
    w.action("actionCancel")->trigger();
    QVERIFY(waitForRun(w, done, 5000));
    QCOMPARE(done.count(), 1);
    const SolveOutcome o = done.first().first().value<SolveOutcome>();
    QVERIFY(o.result);
    QCOMPARE(o.result->status, SolveStatus::Cancelled);
    QVERIFY(!w.runner()->isRunning());
    QVERIFY(w.action("actionRun")->isEnabled());
    // Still usable: edit and run again to the end.
    typeInto(w.editor()->field("$.timing.samples"), "20");
    QVERIFY(w.startOptimise());
    QVERIFY(waitForRun(w, done));
    QCOMPARE(w.lastOutcome()->result->status, SolveStatus::Converged);
  }

  void closingDuringARunCancelsAndJoinsFirst() {
    const QString dir = tmp_.filePath("close-run");
    QDir().mkpath(dir);
    const QString study = writeStudy(dir + "/study.json", paperStudyJson());
    QSettings().clear();
    MainWindow::Options opts;
    opts.study_path = study;
    opts.restore_settings = true;  // close saves them, run or no run
    auto* w = new MainWindow(opts);
    w->show();
    QSignalSpy progress(w->runner(), &EngineRunner::solveProgress);
    QVERIFY(w->startOptimise());
    QVERIFY(progress.wait(30000));
    const QStringList files = folderListing(dir);
    QElapsedTimer t;
    t.start();
    QSignalSpy done(w, &MainWindow::runFinished);
    QVERIFY(w->close());
    // close() itself cancelled the run and joined the worker: nothing is still running, and
    // the cancelled point was handed over before close() returned.
    QVERIFY(!w->runner()->isRunning());
    QCOMPARE(done.count(), 1);
    QCOMPARE(done.first().first().value<SolveOutcome>().result->status, SolveStatus::Cancelled);
    qInfo("close during a run returned after %lld ms", static_cast<long long>(t.elapsed()));
    QVERIFY(t.elapsed() < 2000);
    QCOMPARE(folderListing(dir), files);  // nothing written beside the study, nothing partial
    {
      QSettings s;
      QCOMPARE(s.value("lastStudy").toString(), QFileInfo(study).absoluteFilePath());
      QVERIFY(!s.value("geometry").toByteArray().isEmpty());
    }
    delete w;  // joins nothing more: the worker is gone
    QSettings().clear();
  }

  void saveAndReloadGiveTheSameStudy() {
    const QString study = writeStudy(tmp_.filePath("orig.json"), paperStudyJson());
    MainWindow w(fresh(study));
    typeInto(w.editor()->field("$.contact.friction_coefficient"), "0.6");
    w.editor()->jointTable()->item(2, 3)->setText("1.75");
    QVERIFY(w.document()->isModified());
    QDir(tmp_.path()).mkpath("elsewhere");
    const QString saved = tmp_.filePath("elsewhere/saved.json");
    QVERIFY(w.saveStudyAs(saved));
    QVERIFY(!w.document()->isModified());
    QVERIFY(!w.isWindowModified());
    QCOMPARE(w.document()->path(), saved);
    MainWindow w2(fresh(saved));
    QCOMPARE(w2.document()->path(), saved);
    const Study& a = w.document()->study();
    const Study& b = w2.document()->study();
    QCOMPARE(studyToJson(a), studyToJson(b));
    QCOMPARE(b.problem.contact.friction_coefficient, 0.6);
    QCOMPARE(*b.joints.begin()->second.effort_Nm, 1.75);
    // The model path was rewritten relative to the new folder and still finds the URDF.
    QCOMPARE(w2.document()->prepared().urdfPath(), w.document()->prepared().urdfPath());
  }

  void recentFilesAndTheLastStudyPersist() {
    const QString a = writeStudy(tmp_.filePath("recent-a.json"), paperStudyJson());
    const QString b = writeStudy(tmp_.filePath("recent-b.json"), fastStudyJson());
    {
      MainWindow::Options o;
      o.study_path = a;
      MainWindow w(o);
      QVERIFY(w.openStudy(b));
      QCOMPARE(w.recentFiles().value(0), QFileInfo(b).absoluteFilePath());
      QCOMPARE(w.recentFiles().value(1), QFileInfo(a).absoluteFilePath());
      w.close();
    }
    MainWindow w(MainWindow::Options{});  // no study given: the last one
    QCOMPARE(w.document()->path(), QFileInfo(b).absoluteFilePath());
    QVERIFY(w.recentFiles().contains(QFileInfo(a).absoluteFilePath()));
    QSettings().clear();
  }

  void droppingAStudyOpensIt() {
    const QString study = writeStudy(tmp_.filePath("dropped.json"), fastStudyJson());
    MainWindow w(fresh());
    w.show();
    dropFile(w, study);
    if (QTest::currentTestFailed()) return;
    QCOMPARE(w.document()->path(), QFileInfo(study).absoluteFilePath());
    QCOMPARE(w.document()->study().problem.timing.samples, 20);
  }

  void exportsTrajectoriesAsCsvAndJson() {
    const QString study = writeStudy(tmp_.filePath("export.json"), fastStudyJson());
    MainWindow w(fresh(study));
    QSignalSpy done(&w, &MainWindow::runFinished);
    QVERIFY(w.startOptimise());
    QVERIFY(waitForRun(w, done));
    const QString csv = tmp_.filePath("samples.csv"), js = tmp_.filePath("result.json");
    QVERIFY(w.exportTrajectoriesCsv(csv));
    QVERIFY(w.exportTrajectoriesJson(js));
    std::ifstream in(js.toStdString());
    const json j = json::parse(in);
    QCOMPARE(j["format"].get<std::string>(), std::string("gaitstudio.result"));
    QCOMPARE(j["solution"]["cost_J"].get<double>(), w.lastOutcome()->view.cost_J);
    QCOMPARE(j["samples"]["t_s"].size(), std::size_t(20));
    QFile f(csv);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QStringList lines = QString::fromUtf8(f.readAll()).split('\n', Qt::SkipEmptyParts);
    QCOMPARE(lines.size(), 21);  // header + 20 samples
    QVERIFY(lines[0].startsWith("t_s"));
    // Into a folder that does not exist: a dialog, no file.
    DialogAnswerer answer;
    QVERIFY(!w.exportTrajectoriesCsv(tmp_.filePath("no/such/dir/samples.csv")));
    QVERIFY(QTest::qWaitFor([&] { return !answer.texts.isEmpty(); }, 2000));
    QVERIFY(answer.texts.last().contains("no/such/dir/samples.csv"));
    QVERIFY(!QFile::exists(tmp_.filePath("no/such/dir/samples.csv")));
  }

  // #15 item 2: a chart as an instrument: a click moves the time cursor of every chart (and
  // the CoP, the 3D view) there; the hover reads the values under the mouse; zoom about the
  // mouse and a box zoom, back with a double-click; one chart exported alone, atomically.
  void chartsAreReadLikeAnInstrument() {
    const QString study = writeStudy(tmp_.filePath("charts.json"), fastStudyJson());
    MainWindow w(fresh(study));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QSignalSpy done(&w, &MainWindow::runFinished);
    QVERIFY(w.startOptimise());
    QVERIFY(waitForRun(w, done));
    ResultViews* rv = w.resultViews();
    rv->setCurrentIndex(1);  // the joint curves
    QTest::qWait(50);
    auto* view = qobject_cast<TimeChartView*>(rv->chartView(1));
    QVERIFY(view);
    TimeChart* chart = view->timeChart();
    QVERIFY(chart);
    const double T = w.lastOutcome()->view.step_duration_s;
    auto at = [&](double t, double y) {
      return view->mapFromScene(chart->mapToScene(chart->mapToPosition(QPointF(t, y))));
    };
    const double y_mid = 0.5 * (chart->valueAxis()->min() + chart->valueAxis()->max());
    QTest::mouseClick(view->viewport(), Qt::LeftButton, {}, at(0.4 * T, y_mid));
    const double px = T / chart->plotArea().width();  // one pixel of time
    for (int q = 0; q < 3; ++q)
      QVERIFY(std::abs(rv->jointChart(q)->cursorTime_s() - 0.4 * T) < 3 * px);
    QVERIFY(std::abs(rv->forceChart()->cursorTime_s() - 0.4 * T) < 3 * px);
    QVERIFY(std::abs(rv->time_s() - 0.4 * T) < 3 * px);
    // The hover readout: the time and each shown joint's value, the unit.
    const QString readout = view->readoutAt(at(0.25 * T, y_mid));
    QVERIFY2(readout.startsWith("t = "), qPrintable(readout));
    QVERIFY2(readout.contains("r_knee "), qPrintable(readout));
    QVERIFY2(readout.contains("rad/s"), qPrintable(readout));
    QVERIFY(view->readoutAt(QPointF(2, 2)).isEmpty());  // outside the plot
    // Zoom about the mouse, then back.
    const double t0 = chart->timeAxis()->min(), t1 = chart->timeAxis()->max();
    view->zoomAt(at(0.5 * T, y_mid), 0.5);
    QVERIFY(view->isZoomed());
    QVERIFY(std::abs((chart->timeAxis()->max() - chart->timeAxis()->min()) - 0.5 * (t1 - t0)) <
            1e-9 + 2 * px);
    QTest::mouseDClick(view->viewport(), Qt::LeftButton, {}, at(0.5 * T, y_mid));
    QVERIFY(!view->isZoomed());
    QCOMPARE(chart->timeAxis()->min(), t0);
    QCOMPARE(chart->timeAxis()->max(), t1);
    // A box zoom by dragging: the time axis spans the box.
    QTest::mousePress(view->viewport(), Qt::LeftButton, {}, at(0.2 * T, y_mid + 1.0));
    QTest::mouseMove(view->viewport(), at(0.4 * T, y_mid));
    QTest::mouseMove(view->viewport(), at(0.6 * T, y_mid - 1.0));
    QTest::mouseRelease(view->viewport(), Qt::LeftButton, {}, at(0.6 * T, y_mid - 1.0));
    QVERIFY(view->isZoomed());
    QVERIFY(std::abs(chart->timeAxis()->min() - 0.2 * T) < 3 * px);
    QVERIFY(std::abs(chart->timeAxis()->max() - 0.6 * T) < 3 * px);
    view->resetZoom();
    // One chart alone, as PNG and as SVG; a bad suffix is refused naming the file.
    view->exportTo(tmp_.filePath("one.png"));
    view->exportTo(tmp_.filePath("one.svg"));
    QVERIFY(QImage(tmp_.filePath("one.png")).width() > 100);
    QVERIFY(QFileInfo(tmp_.filePath("one.svg")).size() > 1000);
    try {
      view->exportTo(tmp_.filePath("one.xyz"));
      QFAIL("a .xyz chart was written");
    } catch (const std::exception& e) {
      QVERIFY2(QString::fromUtf8(e.what()).contains("one.xyz"), e.what());
    }
    QVERIFY(!QFileInfo::exists(tmp_.filePath("one.xyz")));
    // A new result is a new chart: not zoomed.
    view->zoomAt(at(0.5 * T, y_mid), 0.5);
    QVERIFY(w.startOptimise());
    QVERIFY(waitForRun(w, done));
    QVERIFY(!qobject_cast<TimeChartView*>(rv->chartView(1))->isZoomed());
  }

  // #15 item 3: every run is kept with the edits that produced it; one pinned as the
  // reference is overlaid (dash-dot) on the joint and ground-force charts, by joint name, and
  // compared in the summary; the overlay stays while other runs are shown, until unpinned.
  void runsAreKeptAndOneIsTheReference() {
    const QString study = writeStudy(tmp_.filePath("runs.json"), fastStudyJson());
    MainWindow w(fresh(study));
    w.show();
    RunHistory* h = w.runHistory();
    QVERIFY(h);
    QCOMPARE(h->records().size(), std::size_t(0));
    QSignalSpy done(&w, &MainWindow::runFinished);
    QVERIFY(w.startOptimise());
    QVERIFY(waitForRun(w, done));
    typeInto(w.editor()->field("$.contact.friction_coefficient"), "0.5");
    QVERIFY(w.startOptimise());
    QVERIFY(waitForRun(w, done));
    QCOMPARE(h->records().size(), std::size_t(2));
    QCOMPARE(h->table()->rowCount(), 2);
    QCOMPARE(h->records()[0].changes, QStringLiteral("first run"));
    QVERIFY2(h->records()[1].changes == QStringLiteral("Friction μ 0.7 → 0.5"),
             qPrintable(h->records()[1].changes));
    QCOMPARE(h->table()->item(1, 6)->text(), h->records()[1].changes);
    const GaitViewData first = h->records()[0].outcome.view;

    // Pin run 1: every joint chart overlays its curves, the force chart its F_z.
    h->table()->selectRow(0);
    h->setReference(h->selectedIndex());
    QCOMPARE(h->referenceIndex(), 0);
    QVERIFY(h->table()->item(0, 0)->text().contains("ref"));
    ResultViews* rv = w.resultViews();
    QVERIFY(rv->hasReference());
    for (int q = 0; q < 3; ++q) {
      JointChart* c = rv->jointChart(q);
      for (int i = 0; i < 12; ++i) {
        QLineSeries* r = c->referenceSeries(i);
        QVERIFY(r);
        QCOMPARE(r->pen().style(), Qt::DashDotLine);
        QCOMPARE(r->count(), static_cast<int>(first.t_s.size()));
      }
    }
    QLineSeries* ref_q0 = rv->jointChart(0)->referenceSeries(0);
    for (int k = 0; k < ref_q0->count(); ++k)
      QCOMPARE(ref_q0->at(k).y(), first.q_rad[static_cast<std::size_t>(k)](0));
    QVERIFY(rv->forceChart()->referenceNormalSeries());
    // The summary compares: J of both and the difference, peaks per joint against limits.
    const QString cmp = rv->comparisonHtml();
    QVERIFY(cmp.contains("Against the reference"));
    QVERIFY(cmp.contains(QString::number(first.cost_J, 'g', 4)));
    QVERIFY(cmp.contains(QString::number(w.lastOutcome()->view.cost_J, 'g', 4)));
    QVERIFY(cmp.contains("max |Γ|"));
    QVERIFY(rv->summary()->toHtml().contains("Against the reference"));
    // The report of the shown result (MainWindow hands it a copy) carries the comparison.
    const GaitViewData shown_copy = w.lastOutcome()->view;
    QVERIFY(rv->isShownResult(shown_copy));
    QVERIFY(!rv->isShownResult(first));
    const QString report_html = rv->reportHtml(*w.lastOutcome()->prepared, shown_copy);
    QVERIFY(report_html.contains("Against the reference"));
    QVERIFY(report_html.contains("Peaks per joint against their limits"));
    QCOMPARE(report_html.count("Peaks"), 1);  // once: the comparison's, both runs
    QVERIFY(!rv->reportHtml(*w.lastOutcome()->prepared, first).contains("Against the reference"));
    // Show (the button, on the selected run) brings run 1 back and keeps the reference.
    h->table()->selectRow(0);
    QPushButton* show = nullptr;
    for (QPushButton* b : h->findChildren<QPushButton*>()) {
      if (b->text() == QLatin1String("Show")) show = b;
    }
    QVERIFY(show && show->isEnabled());
    QTest::mouseClick(show, Qt::LeftButton);
    QCOMPARE(w.lastOutcome()->view.cost_J, first.cost_J);
    QVERIFY(w.resultBanner()->text().contains("run of"));
    QVERIFY(rv->jointChart(1)->referenceSeries(3));
    // A reference of a longer T_s widens the time axis, and the limit lines reach its end; a
    // shorter one narrows it back to the shown T_s.
    const double T = first.step_duration_s;
    GaitViewData longer = first;
    for (double& t : longer.t_s) t *= 1.5;
    longer.step_duration_s = 1.5 * T;
    QVERIFY(rv->setReference(longer, "longer"));
    QCOMPARE(rv->jointChart(0)->timeAxis()->max(), 1.5 * T);
    QCOMPARE(rv->jointChart(0)->upperLimitSeries(2)->at(1).x(), 1.5 * T);
    QCOMPARE(rv->forceChart()->timeAxis()->max(), 1.5 * T);
    QVERIFY(rv->setReference(first, "run 1"));
    QCOMPARE(rv->jointChart(0)->timeAxis()->max(), T);
    QCOMPARE(rv->jointChart(0)->upperLimitSeries(2)->at(1).x(), T);
    // Unticking a joint hides its reference line with it.
    std::bitset<12> shown = rv->jointsShown();
    shown.reset(3);
    rv->setJointsShown(shown);
    QVERIFY(!rv->jointChart(0)->referenceSeries(3)->isVisible());
    QVERIFY(rv->jointChart(0)->referenceSeries(4)->isVisible());
    shown.set(3);
    rv->setJointsShown(shown);
    // A joint the reference lacks gets no overlay line (another model's run).
    GaitViewData other = first;
    other.joint_names[4] = "not_a_joint";
    rv->setReference(other, "another robot");
    QVERIFY(!rv->jointChart(0)->referenceSeries(4));
    QVERIFY(rv->jointChart(0)->referenceSeries(5));
    QVERIFY(rv->comparisonHtml().contains("not in it"));
    // Unpin: the overlays go.
    h->setReference(0);
    h->setReference(-1);
    QVERIFY(!rv->hasReference());
    QVERIFY(!rv->jointChart(0)->referenceSeries(0));
    QVERIFY(!rv->forceChart()->referenceNormalSeries());
    QVERIFY(rv->comparisonHtml().isEmpty());
    // A run that evaluated nothing is listed but cannot be the reference.
    SolveOutcome failed = h->records()[0].outcome;
    failed.view = GaitViewData{};
    h->add(failed);
    h->table()->selectRow(2);
    QPushButton* pin = nullptr;
    for (QPushButton* b : h->findChildren<QPushButton*>()) {
      if (b->text() == QLatin1String("Pin as reference")) pin = b;
    }
    QVERIFY(pin && !pin->isEnabled());
    h->setReference(2);
    QCOMPARE(h->referenceIndex(), -1);
    QVERIFY(!rv->setReference(GaitViewData{}, "empty"));
    QVERIFY(!rv->hasReference());
    // An edit makes the shown result stale: the report says so at its top.
    typeInto(w.editor()->field("$.contact.friction_coefficient"), "0.6");
    QVERIFY(w.resultIsStale());
    QVERIFY(rv->reportHtml(*w.lastOutcome()->prepared, w.lastOutcome()->view).contains("⚠"));
    // The differences in words, more than a few shortened; a change past the 6th digit shown.
    QVERIFY(RunHistory::differences(R"({"T":0.58})", R"({"T":0.5800001})", nullptr)
                .contains("in the 7th digit or later"));
    QCOMPARE(
        RunHistory::differences(R"({"a":1,"b":{"c":2}})", R"({"a":1,"b":{"c":3},"d":4})", nullptr),
        QStringLiteral("$.b.c 2 → 3; $.d set to 4"));
    QCOMPARE(RunHistory::differences(R"({"a":1})", R"({"a":1})", nullptr),
             QStringLiteral("no change"));
    QVERIFY(RunHistory::differences(R"({})", R"({"a":1,"b":2,"c":3,"d":4,"e":5,"f":6})", nullptr)
                .endsWith("and 2 more"));
  }

  // #15 item 6: File ▸ Export ▸ Robot trajectory writes the engine's trajectory.csv of the
  // shown result (N steps, resampled, world frame), atomically; its dialog counts the rows,
  // refuses what the engine refuses, remembers its choices and says when the result is stale.
  void exportsTheRobotTrajectory() {
    const QString study = writeStudy(tmp_.filePath("robot.json"), fastStudyJson());
    MainWindow w(fresh(study));
    QVERIFY(!w.action("actionExportRobotTrajectory")->isEnabled());  // nothing solved yet
    QSignalSpy done(&w, &MainWindow::runFinished);
    QVERIFY(w.startOptimise());
    QVERIFY(waitForRun(w, done));
    QVERIFY(w.action("actionExportRobotTrajectory")->isEnabled());
    const double T = w.lastOutcome()->view.step_duration_s;
    const QString path = tmp_.filePath("trajectory.csv");
    QVERIFY(w.exportRobotTrajectory(path, {100.0, 3, true}));
    QVERIFY(w.statusBar()->currentMessage().contains("3 steps at 100 Hz"));
    QFile f(path);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QStringList lines = QString::fromUtf8(f.readAll()).split('\n', Qt::SkipEmptyParts);
    QCOMPARE(lines.size(), 1 + static_cast<int>(std::floor(3 * T * 100.0 + 1e-9)) + 1);
    QVERIFY(lines[0].startsWith("t_s,step,stance_sole,q_"));
    QVERIFY(lines[0].contains("_deg,"));
    QVERIFY(lines[0].endsWith("com_x_m,com_y_m,com_z_m"));
    QVERIFY(lines[1].startsWith("0,0,r_sole,"));
    // Refused options: a dialog naming what is wrong, nothing written.
    {
      DialogAnswerer answer;
      QVERIFY(!w.exportRobotTrajectory(tmp_.filePath("bad.csv"), {1e5, 1000, false}));
      QVERIFY(QTest::qWaitFor([&] { return !answer.texts.isEmpty(); }, 2000));
      QVERIFY(answer.texts.last().contains("lower the rate or the steps"));
      QVERIFY(!QFile::exists(tmp_.filePath("bad.csv")));
    }
    // The dialog: rows counted, refusals in words with Export off, choices remembered.
    QSettings().remove("trajectoryExport");
    {
      TrajectoryExportDialog dlg(0.58, false);
      QVERIFY(dlg.staleLabel()->isHidden());
      QCOMPARE(dlg.options().steps, 2);  // the engine's and the CLI's default: one period
      dlg.setOptions({500.0, 2, false});
      QVERIFY2(dlg.summaryLabel()->text().contains("581 rows"),
               qPrintable(dlg.summaryLabel()->text()));
      auto* ok = dlg.findChild<QDialogButtonBox*>()->button(QDialogButtonBox::Ok);
      QVERIFY(ok->isEnabled());
      dlg.setOptions({100000.0, 1000, false});
      QVERIFY(dlg.summaryLabel()->text().contains("lower the rate or the steps"));
      QVERIFY(!ok->isEnabled());
      dlg.setOptions({1000.0, 4, true});
      dlg.remember();
    }
    TrajectoryExportDialog again(0.58, true);
    QVERIFY(!again.staleLabel()->isHidden());
    QCOMPARE(again.options().rate_Hz, 1000.0);
    QCOMPARE(again.options().steps, 4);
    QVERIFY(again.options().degrees);
    QSettings().remove("trajectoryExport");
  }

  // #15 part 1: the summary says what limits the gait, one line per family and joint, and a
  // click on a line moves the time cursor (charts, CoP, 3D) to where it is worst.
  void theSummarySaysWhatLimitsTheGaitAndALineMovesTheCursor() {
    const QString study = writeStudy(tmp_.filePath("limits.json"), fastStudyJson());
    MainWindow w(fresh(study));
    w.show();
    QSignalSpy done(&w, &MainWindow::runFinished);
    QVERIFY(w.startOptimise());
    QVERIFY(waitForRun(w, done));
    const GaitViewData& v = w.lastOutcome()->view;
    QVERIFY(!v.what_limits.empty());
    ResultViews* rv = w.resultViews();
    const QString text = rv->summary()->toPlainText();
    QVERIFY(text.contains("What limits it"));
    for (const GaitViewData::Limit& l : v.what_limits)
      QVERIFY2(text.contains(QString::fromStdString(l.text)), l.text.c_str());
    QVERIFY(!text.contains("Active constraints"));
    // The last line with a time: a click (the browser's anchor) moves the cursor there.
    int k = -1;
    for (std::size_t i = 0; i < v.what_limits.size(); ++i)
      if (std::isfinite(v.what_limits[i].time_s) && v.what_limits[i].time_s > 0)
        k = static_cast<int>(i);
    QVERIFY(k >= 0);
    rv->setTime(0.0);
    QSignalSpy moved(rv, &ResultViews::timeChanged);
    Q_EMIT rv->summary()->anchorClicked(QUrl(QStringLiteral("limit:%1").arg(k)));
    QCOMPARE(rv->time_s(), v.what_limits[static_cast<std::size_t>(k)].time_s);
    QCOMPARE(moved.count(), 1);
    Q_EMIT rv->summary()->anchorClicked(QUrl(QStringLiteral("limit:999")));  // ignored
    Q_EMIT rv->summary()->anchorClicked(QUrl(QStringLiteral("https://example.org")));
    QCOMPARE(rv->time_s(), v.what_limits[static_cast<std::size_t>(k)].time_s);
  }

  void chartsHoldTheResultAndExportEveryFormat() {
    const QString study = writeStudy(tmp_.filePath("charts.json"), fastStudyJson());
    MainWindow w(fresh(study));
    w.show();
    QSignalSpy done(&w, &MainWindow::runFinished);
    QVERIFY(w.startOptimise());
    QVERIFY(waitForRun(w, done));
    const GaitViewData& v = w.lastOutcome()->view;
    ResultViews* rv = w.resultViews();
    for (int quantity = 0; quantity < 3; ++quantity) {
      JointChart* c = rv->jointChart(quantity);
      QVERIFY(c);
      for (int i = 0; i < 12; ++i) {
        QLineSeries* series = c->jointSeries(i);
        QCOMPARE(series->count(), static_cast<int>(v.t_s.size()));
        for (int k = 0; k < series->count(); ++k) {
          const Vector12d& row = quantity == 0   ? v.q_rad[k]
                                 : quantity == 1 ? v.qd_radps[k]
                                                 : v.torque_Nm[k];
          QCOMPARE(series->at(k).x(), v.t_s[k]);
          QCOMPARE(series->at(k).y(), row[i]);
        }
      }
    }
    QLineSeries* fz = rv->forceChart()->normalForceSeries();
    QCOMPARE(fz->count(), static_cast<int>(v.t_s.size()));
    for (int k = 0; k < fz->count(); ++k) QCOMPARE(fz->at(k).y(), v.force_S_N[k].z());
    QCOMPARE(rv->forceChart()->weightSeries()->at(0).y(), v.weight_N);
    QCOMPARE(rv->frictionChart()->frictionCoefficientSeries()->at(0).y(), v.friction_coefficient);
    QCOMPARE(rv->copView()->data().cop_S_m.size(), v.cop_S_m.size());
    for (std::size_t k = 0; k < v.cop_S_m.size(); ++k)
      QCOMPARE(rv->copView()->data().cop_S_m[k], w.lastOutcome()->result->evaluation.cop_S_m[k]);
    QCOMPARE(rv->copView()->data().sole_length_m, 0.18);
    // The checklist hides a joint in all three charts.
    rv->jointList()->item(4)->setCheckState(Qt::Unchecked);
    QVERIFY(!rv->jointsShown()[4]);
    for (int quantity = 0; quantity < 3; ++quantity)
      QVERIFY(!rv->jointChart(quantity)->jointSeries(4)->isVisible());
    QVERIFY(rv->jointChart(0)->jointSeries(5)->isVisible());
    // One playback time for every chart, folded into the half step.
    rv->setTime(v.step_duration_s + 0.1);
    QVERIFY(std::abs(rv->jointChart(2)->cursorTime_s() - 0.1) < 1e-12);
    QVERIFY(std::abs(rv->forceChart()->cursorTime_s() - 0.1) < 1e-12);
    QVERIFY(std::abs(rv->copView()->cursorTime_s() - 0.1) < 1e-12);
    // Every chart in every format, and the report.
    for (const QString& fmt :
         {QStringLiteral("png"), QStringLiteral("svg"), QStringLiteral("pdf")}) {
      const QString dir = tmp_.filePath("charts-" + fmt);
      QDir().mkpath(dir);
      QVERIFY2(w.exportCharts(dir, fmt), qPrintable(w.lastError()));
      for (const QString& name : ResultViews::chartNames()) {
        const QString file = QDir(dir).filePath(name + "." + fmt);
        QFile f(file);
        QVERIFY2(f.open(QIODevice::ReadOnly), qPrintable(file));
        const QByteArray bytes = f.readAll();
        if (fmt == "png") {
          QImage img;
          QVERIFY(img.loadFromData(bytes, "PNG"));
          QVERIFY(img.width() > 100 && img.height() > 100);
          QSet<QRgb> colours;
          for (int y = 0; y < img.height(); y += 4) {
            for (int x = 0; x < img.width(); x += 4) colours.insert(img.pixel(x, y));
          }
          QVERIFY2(colours.size() > 10, qPrintable(file + ": looks blank"));
        } else if (fmt == "svg") {
          QXmlStreamReader xml(bytes);
          int paths = 0;
          while (!xml.atEnd()) {
            if (xml.readNext() == QXmlStreamReader::StartElement &&
                (xml.name() == QStringLiteral("path") || xml.name() == QStringLiteral("polyline")))
              ++paths;
          }
          QVERIFY2(!xml.hasError(), qPrintable(xml.errorString()));
          QVERIFY2(paths > 3, qPrintable(file));
        } else {
          QVERIFY(bytes.startsWith("%PDF"));
        }
      }
    }
    const QString report = tmp_.filePath("report.pdf");
    QVERIFY2(w.exportReport(report), qPrintable(w.lastError()));
    QFile r(report);
    QVERIFY(r.open(QIODevice::ReadOnly));
    const QByteArray pdf = r.readAll();
    QVERIFY(pdf.startsWith("%PDF"));
    QVERIFY(pdf.size() > 20000);  // text and six vector plots
    QCOMPARE(pdf.count("/Type /Page\n") + pdf.count("/Type /Page\r") + pdf.count("/Type /Page "),
             2);  // two pages (issue #15 item 8)
    // Overrides summarised, not listed one by one.
    Study st = w.document()->study();
    st.joints.clear();
    for (const std::string& j : w.lastOutcome()->view.joint_names)
      st.joints[j].velocity_radps = 4.0;
    QCOMPARE(ResultViews::overridesInWords(st),
             QStringLiteral("all 12 leg joints: velocity 4 rad/s"));
    st.joints["r_knee"].effort_Nm = 2.0;
    st.joints["l_knee"].effort_Nm = 2.0;
    QVERIFY2(ResultViews::overridesInWords(st) ==
                 QStringLiteral("10 joints (l_ankle_pitch, l_ankle_roll, l_hip_pitch, l_hip_roll, "
                                "l_hip_yaw, r_ankle_pitch, r_ankle_roll, r_hip_pitch, r_hip_roll, "
                                "r_hip_yaw): velocity 4 rad/s; l_knee, r_knee: velocity 4 rad/s, "
                                "effort 2 N m"),
             qPrintable(ResultViews::overridesInWords(st)));
    st.joints.clear();
    QCOMPARE(ResultViews::overridesInWords(st), QStringLiteral("none (the URDF's limits)"));
    // Into a folder that does not exist: a dialog naming it, nothing written.
    DialogAnswerer answer;
    QVERIFY(!w.exportCharts(tmp_.filePath("nowhere"), "svg"));
    QVERIFY(w.lastError().contains("nowhere"));
    QVERIFY(!QFileInfo::exists(tmp_.filePath("nowhere")));
  }

  // Run ▸ Design study…: a 3x2 map fills in live, one cell per reported point; the cells are
  // the result's, coloured by the metric, infeasible ones hatched; a click opens the point's
  // gait labelled as that map point; export writes the CLI's files; a point the study refuses
  // is crossed out with the reason; bad settings are refused before anything runs; cancel.
  void theDesignStudyDialogFillsLiveOpensAPointAndExports() {
    const QString study = writeStudy(tmp_.filePath("map-base.json"), fastStudyJson());
    MainWindow w(fresh(study));
    QVERIFY(w.action("actionDesignStudy")->isEnabled());
    w.action("actionDesignStudy")->trigger();
    auto* dlg = w.findChild<DesignStudyDialog*>();
    QVERIFY(dlg);
    QVERIFY(dlg->isVisible());

    dlg->setAxes("contact.nope=1:2:1");
    QVERIFY(!dlg->start());
    QVERIFY2(dlg->statusLabel()->text().contains("not a setting of the study"),
             qPrintable(dlg->statusLabel()->text()));
    QVERIFY(!w.runner()->isRunning());

    dlg->setAxes("contact.sole_length_m=0.14:0.18:0.02", "timing.step_duration_s=0.5:0.6:0.1");
    dlg->setJobs(2);
    std::vector<int> filled;  // points reported, at each tick
    connect(w.runner(), &EngineRunner::mapProgress, dlg,
            [&] { filled.push_back(dlg->reportedPoints()); });
    auto cellsShowing = [&] {  // cells showing a value
      int n = 0;
      for (int r = 0; r < dlg->grid()->rowCount(); ++r)
        for (int c = 0; c < dlg->grid()->columnCount(); ++c)
          n += dlg->grid()->item(r, c)->text() != QStringLiteral("…") ? 1 : 0;
      return n;
    };
    QSignalSpy finished(dlg, &DesignStudyDialog::mapFinished);
    QVERIFY(dlg->start());
    QCOMPARE(dlg->grid()->columnCount(), 3);
    QCOMPARE(dlg->grid()->rowCount(), 2);
    QVERIFY(finished.wait(120000));
    QVERIFY(dlg->outcome());
    const MapResult& map = *dlg->outcome()->result;
    QCOMPARE(map.points.size(), std::size_t{6});
    QVERIFY(filled.size() >= 6);
    QCOMPARE(filled.front(), 1);  // live: the first report fills one cell
    QCOMPARE(*std::max_element(filled.begin(), filled.end()), 6);
    for (int k = 0; k < 6; ++k) {
      const MapPoint& p = map.points[static_cast<std::size_t>(k)];
      QCOMPARE(dlg->valueOf(k), p.solve.result.evaluation.cost_J);
      const auto [r, c] = dlg->cellOf(k);
      const QTableWidgetItem* cell = dlg->grid()->item(r, c);
      QCOMPARE(cell->background().style(), p.solve.feasible ? Qt::SolidPattern : Qt::BDiagPattern);
      QVERIFY(cell->toolTip().contains("J_Γ"));
      QVERIFY(cell->toolTip().contains("contact.sole_length_m = "));
    }
    // For a reviewer's eyes: the dialog as the user sees it.
    QDir().mkpath(GAITSTUDIO_TEST_OUTPUT_DIR);
    dlg->grab().save(QStringLiteral(GAITSTUDIO_TEST_OUTPUT_DIR) + "/design-study-dialog.png");
    // The second axis grows upwards: T_s 0.6 on the top row.
    QCOMPARE(dlg->grid()->verticalHeaderItem(0)->text(), QStringLiteral("0.6"));
    QCOMPARE(dlg->cellOf(5), std::make_pair(0, 2));
    // Another metric: the cells show the point's joint work per metre.
    dlg->setMetric(DesignStudyDialog::Metric::WorkPerMetre);
    const double work = dlg->valueOf(1);
    QVERIFY(std::isfinite(work) && work > 0);
    QCOMPARE(work, summarizeResult(*map.prepared[1], map.points[1].solve.result.evaluation)
                       .energy.positive_work_per_m_J_per_m);
    // A click opens the gait, labelled as that map point; the editor still holds the map's
    // base study, so it is not stale.
    const auto [r1, c1] = dlg->cellOf(1);
    QTest::mouseClick(dlg->grid()->viewport(), Qt::LeftButton, {},
                      dlg->grid()->visualRect(dlg->grid()->model()->index(r1, c1)).center());
    QVERIFY(w.lastOutcome());
    QVERIFY2(w.lastOutcome()->source.contains("map point contact.sole_length_m=0.16, "
                                              "timing.step_duration_s=0.5"),
             qPrintable(w.lastOutcome()->source));
    QCOMPARE(w.lastOutcome()->view.cost_J, map.points[1].solve.result.evaluation.cost_J);
    QVERIFY(!w.resultIsStale());
    // The chart shows the same points and values; a click on it opens a point too.
    QCOMPARE(dlg->chart()->data().points.size(), std::size_t{6});
    for (int k = 0; k < 6; ++k) {
      QCOMPARE(dlg->chart()->data().points[static_cast<std::size_t>(k)].value, dlg->valueOf(k));
      QCOMPARE(dlg->chart()->data().points[static_cast<std::size_t>(k)].feasible,
               map.points[static_cast<std::size_t>(k)].solve.feasible);
    }
    QCOMPARE(dlg->chart()->data().metric, std::string("positive_work_per_m_J_per_m"));
    Q_EMIT dlg->chart()->pointClicked(4);
    QVERIFY(
        w.lastOutcome()->source.contains("map point contact.sole_length_m=0.16, "
                                         "timing.step_duration_s=0.6"));
    // Export: map.csv and map.json, as the CLI writes them, and the shown metric's chart.
    const QStringList files = dlg->exportTo(tmp_.filePath("map-export"));
    QCOMPARE(files.size(), 4);
    QVERIFY(QFileInfo::exists(tmp_.filePath("map-export/map-positive_work_per_m_J_per_m.png")));
    QVERIFY(QFileInfo::exists(tmp_.filePath("map-export/map-positive_work_per_m_J_per_m.svg")));
    std::ifstream in(tmp_.filePath("map-export/map.json").toStdString());
    const json j = json::parse(in);
    QCOMPARE(j["points"].size(), std::size_t{6});
    QCOMPARE(j["study"].get<std::string>(), QFileInfo(study).absoluteFilePath().toStdString());
    // File ▸ Open of a map.json (the CLI's, or this export): shown in the dialog as run here,
    // its points open with their gaits.
    const std::vector<double> costs = [&] {
      std::vector<double> c;
      for (const MapPoint& p : map.points) c.push_back(p.solve.result.evaluation.cost_J);
      return c;
    }();
    QVERIFY(w.openStudy(tmp_.filePath("map-export/map.json")));
    QVERIFY2(dlg->statusLabel()->text().startsWith("From "),
             qPrintable(dlg->statusLabel()->text()));
    dlg->setMetric(DesignStudyDialog::Metric::Cost);
    // (Re-evaluated from the parameters: the solver's gait to rounding.)
    for (int k = 0; k < 6; ++k)
      QVERIFY(std::abs(dlg->valueOf(k) - costs[static_cast<std::size_t>(k)]) <=
              1e-9 * costs[static_cast<std::size_t>(k)]);
    QVERIFY(dlg->openPoint(3));
    QVERIFY(w.lastOutcome()->source.contains("of the map file"));
    QVERIFY(std::abs(w.lastOutcome()->view.cost_J - costs[3]) <= 1e-9 * costs[3]);

    // A value the study refuses: that point is crossed out, with the reason.
    dlg->setAxes("contact.friction_coefficient=9.5:10.5:0.5");
    dlg->setMetric(DesignStudyDialog::Metric::Cost);
    QVERIFY(dlg->start());
    QVERIFY(finished.wait(120000));
    const auto [r2, c2] = dlg->cellOf(2);
    QCOMPARE(dlg->grid()->item(r2, c2)->text(), QStringLiteral("not posed"));
    QCOMPARE(dlg->grid()->item(r2, c2)->background().style(), Qt::DiagCrossPattern);
    QVERIFY(dlg->grid()->item(r2, c2)->toolTip().contains("out of range"));
    QVERIFY(!dlg->openPoint(2));

    // Cancel: a larger map ends early, saying so.
    dlg->setAxes("contact.sole_length_m=0.12:0.24:0.01", "timing.step_duration_s=0.4:0.7:0.05");
    QVERIFY(dlg->start());
    QVERIFY(QTest::qWaitFor([&] { return filled.size() > 20; }, 60000));
    // Live: the cells follow the reports within a tenth of a second, while the map runs.
    QVERIFY(QTest::qWaitFor([&] { return cellsShowing() > 0; }, 2000));
    QVERIFY(w.runner()->isRunning());
    dlg->cancel();
    QVERIFY(finished.wait(60000));
    QVERIFY(dlg->outcome()->result->cancelled);
    QVERIFY(dlg->statusLabel()->text().startsWith("Cancelled."));
  }

  void theSweepDialogRunsAndOpensAPoint() {
    const QString study = writeStudy(tmp_.filePath("sweep.json"), fastStudyJson());
    MainWindow w(fresh(study));
    SweepDialog* dlg = startSweep<MainWindow, SweepDialog>(w, 0.28, 0.32, 0.02);
    QVERIFY(dlg);
    QSignalSpy finished(dlg, &SweepDialog::sweepFinished);
    QVERIFY(finished.wait(120000));
    QVERIFY(dlg->outcome());
    QCOMPARE(dlg->table()->rowCount(), 3);
    QVERIFY(dlg->statusLabel()->text().contains("feasible"));
    // Each speed says what limits it most: its result's first limit line.
    QCOMPARE(dlg->table()->columnCount(), 6);
    for (int row = 0; row < 3; ++row) {
      const SweepPoint& p = dlg->outcome()->result->points[static_cast<std::size_t>(row)];
      const std::vector<LimitingGroup> g =
          limitsOfSolve(*dlg->outcome()->prepared->withImposedSpeed(p.speed_mps), p.result);
      QVERIFY(!g.empty());
      QCOMPARE(dlg->table()->item(row, 5)->text(), QString::fromStdString(describeLimit(g[0])));
    }
    QVERIFY(dlg->openGridPoint(1));
    QVERIFY(w.lastOutcome());
    QVERIFY(std::abs(w.lastOutcome()->view.speed_mps - 0.30) < 1e-6);
    // The time cursor is where the point's first limit with a time is worst (this one's first
    // is the take-off, a half-step row).
    const auto& limits = w.lastOutcome()->view.what_limits;
    const auto timed = std::find_if(limits.begin(), limits.end(),
                                    [](const auto& l) { return std::isfinite(l.time_s); });
    QVERIFY(timed != limits.end());
    QCOMPARE(w.resultViews()->time_s(), timed->time_s);
    QVERIFY(!dlg->openGridPoint(7));
    // The J-against-speed chart: a click on a point opens that speed's gait.
    auto* view = qobject_cast<QChartView*>(dlg->chartView());
    QVERIFY(view);
    auto* chart = qobject_cast<SweepChart*>(view->chart());
    QVERIFY(chart);
    QCOMPARE(chart->feasibleGridSeries()->count(), 3);
    Q_EMIT chart->pointClicked(2);
    QVERIFY(std::abs(w.lastOutcome()->view.speed_mps - 0.32) < 1e-6);
    // Export: the files gaitstudio-cli sweep writes, and the chart; they read back.
    QVERIFY(dlg->findChild<QPushButton*>("closeSweep"));
    QVERIFY(dlg->findChild<QPushButton*>("exportSweep")->isEnabled());
    const QString out = tmp_.filePath("sweep-export");
    const QStringList files = dlg->exportTo(out);
    QCOMPARE(files.size(), 3 + 2 + 2);  // three result files, sweep.csv and .json, PNG and SVG
    for (const char* name : {"sweep.csv", "sweep.json", "plot-sweep.png", "plot-sweep.svg"})
      QVERIFY2(QFileInfo::exists(out + "/" + name), qPrintable(name));
    const OpenedSweep back = openSweepFile((out + "/sweep.json").toStdString());
    QCOMPARE(back.result.points.size(), std::size_t{3});
    QCOMPARE(back.study_path, QFileInfo(study).absoluteFilePath().toStdString());
    for (std::size_t i = 0; i < 3; ++i) {
      const SweepPoint& p = dlg->outcome()->result->points[i];
      QCOMPARE(back.result.points[i].speed_mps, p.speed_mps);
      QVERIFY(std::abs(back.result.points[i].result.evaluation.cost_J -
                       p.result.evaluation.cost_J) <= 1e-9 * std::abs(p.result.evaluation.cost_J));
    }
    dlg->findChild<QPushButton*>("closeSweep")->click();
    QVERIFY(!dlg->isVisible());
  }

  // Every runner signal is emitted on the GUI thread, whichever thread (the worker, the
  // sweep's pool) produced it: a direct connection or a QSignalSpy never runs on a worker.
  // The progress of a run arrives before its outcome, also when wait() hands it over.
  void everyRunnerSignalComesOnTheGuiThreadAndProgressBeforeTheOutcome() {
    const QString path = writeStudy(tmp_.filePath("runner-threads.json"), fastStudyJson());
    const Study study = loadStudyFile(path.toStdString());
    const QString dir = QFileInfo(path).absolutePath();
    EngineRunner runner;
    QThread* const gui = QThread::currentThread();
    int off_gui = 0, progress = 0, after_outcome = 0, outcomes = 0;
    bool ended = false;  // the current run's outcome has been emitted
    auto check = [&] { off_gui += QThread::currentThread() != gui; };
    auto tick = [&] {
      check();
      ++progress;
      after_outcome += ended;
    };
    auto outcome = [&] {
      check();
      ++outcomes;
      ended = true;
    };
    connect(
        &runner, &EngineRunner::solveProgress, &runner, [&](const IterationReport&) { tick(); },
        Qt::DirectConnection);
    connect(
        &runner, &EngineRunner::sweepProgress, &runner, [&](const SweepTick&) { tick(); },
        Qt::DirectConnection);
    connect(
        &runner, &EngineRunner::solveFinished, &runner, [&](const SolveOutcome&) { outcome(); },
        Qt::DirectConnection);
    connect(
        &runner, &EngineRunner::sweepFinished, &runner, [&](const SweepOutcome&) { outcome(); },
        Qt::DirectConnection);
    connect(&runner, &EngineRunner::started, &runner, check, Qt::DirectConnection);
    connect(&runner, &EngineRunner::idle, &runner, check, Qt::DirectConnection);

    QVERIFY(runner.startSolve(study, dir));
    QVERIFY(QTest::qWaitFor([&] { return outcomes == 1; }, 60000));
    const int solve_ticks = progress;
    QVERIFY(solve_ticks > 0);

    SweepSettings s;
    s.speeds_mps = {0.20, 0.24, 0.28};
    s.jobs = 3;  // the pool's threads report too
    s.refine_steps = 0;
    QCOMPARE(after_outcome, 0);
    ended = false;
    QVERIFY(runner.startSweep(study, dir, s));
    runner.wait();  // the hand-over without the event loop: queued progress is delivered first
    QCOMPARE(outcomes, 2);
    QVERIFY(progress >= solve_ticks + 3);
    QCOMPARE(after_outcome, 0);
    QCOMPARE(off_gui, 0);
    QCoreApplication::processEvents();  // nothing is left to arrive late
    QCOMPARE(after_outcome, 0);
  }

  void aSweepCanBeCancelled() {
    const QString study = writeStudy(tmp_.filePath("sweep-cancel.json"), paperStudyJson());
    MainWindow w(fresh(study));
    w.action("actionSweep")->trigger();
    auto* dlg = w.findChild<SweepDialog*>();
    QVERIFY(dlg);
    dlg->setRange(0.10, 0.40, 0.02);
    QSignalSpy ticks(w.runner(), &EngineRunner::sweepProgress);
    QSignalSpy finished(dlg, &SweepDialog::sweepFinished);
    QVERIFY(dlg->start());
    QVERIFY(
        !w.action("actionRun")->isEnabled());  // one run at a time: Optimise waits for the sweep
    QVERIFY(w.action("actionCancel")->isEnabled());
    QVERIFY(ticks.wait(60000));                                   // at least one speed solved
    QVERIFY(dlg->statusLabel()->text().contains("solves done"));  // per-speed progress shown
    dlg->cancel();
    QVERIFY(finished.wait(30000));
    QVERIFY(dlg->outcome());
    QVERIFY(dlg->outcome()->result->cancelled);
    QVERIFY(dlg->statusLabel()->text().startsWith("Cancelled"));
    QVERIFY(QTest::qWaitFor([&] { return !w.runner()->isRunning(); }, 5000));
    QVERIFY(w.action("actionRun")->isEnabled());  // the app is usable again
  }

  void aFailedSaveShowsADialogAndKeepsTheStudy() {
    MainWindow w(fresh());
    typeInto(w.editor()->field("$.contact.friction_coefficient"), "0.65");
    const QString before = w.document()->path();
    DialogAnswerer answer;
    QVERIFY(!w.saveStudyAs(tmp_.filePath("no/such/folder/study.json")));
    QVERIFY(QTest::qWaitFor([&] { return !answer.texts.isEmpty(); }, 2000));
    QVERIFY(answer.titles.last().contains("save"));
    QVERIFY2(w.lastError().contains("no/such/folder/study.json"), qPrintable(w.lastError()));
    QCOMPARE(w.document()->path(), before);
    QVERIFY(w.document()->isModified());  // the edit is still there, unsaved
    QCOMPARE(w.document()->study().problem.contact.friction_coefficient, 0.65);
    QVERIFY(!QFileInfo::exists(tmp_.filePath("no")));
  }

  // A URDF dropped on the window (or chosen with File ▸ New Study from URDF…) is analysed as
  // `gaitstudio-cli init` does; the dialog says what was found, and Save writes the scaled
  // study where the user chooses and opens it. Cancel, or a URDF the analysis refuses, keeps
  // the current study and writes nothing.
  void aDroppedUrdfBecomesANewStudyAfterTheAnalysis() {
    const QString urdf =
        QStringLiteral(GAITSTUDIO_MODELS_DIR) + "/humanoids/atlas10_description/urdf/atlas10.urdf";
    MainWindow w(fresh());
    w.show();
    const QString first = w.document()->path();
    {
      ButtonBoxAnswerer cancel("newStudyDialog", QDialogButtonBox::Cancel);
      dropFile(w, urdf);
      QCOMPARE(cancel.summaries.size(), 1);
      QVERIFY2(cancel.summaries.value(0).startsWith(
                   "<b>atlas10</b>: two six-joint legs from 'pelvis', 11 other joints locked"),
               qPrintable(cancel.summaries.value(0)));
      QCOMPARE(w.document()->path(), first);
    }
    const QString target = tmp_.filePath("made/atlas10-walk.json");
    QDir().mkpath(tmp_.filePath("made"));
    {
      ButtonBoxAnswerer save("newStudyDialog", QDialogButtonBox::Save);
      FileDialogAnswerer files(target);
      dropFile(w, urdf);
      QCOMPARE(save.summaries.size(), 1);
      QCOMPARE(files.answered, 1);
    }
    QCOMPARE(w.document()->path(), QFileInfo(target).absoluteFilePath());
    QVERIFY(!w.document()->isModified());
    QCOMPARE(w.document()->prepared().urdfPath(), QFileInfo(urdf).absoluteFilePath().toStdString());
    QCOMPARE(w.document()->prepared().chain().joints().size(), std::size_t{12});
    QVERIFY(w.action("actionRun")->isEnabled());
    // The file is the one init writes: the model path relative to the study's folder and the
    // same scaled settings.
    const json written = json::parse(std::ifstream(target.toStdString()));
    QCOMPARE(QString::fromStdString(written["model"]["urdf"].get<std::string>()),
             QDir(tmp_.filePath("made")).relativeFilePath(urdf));
    const NewStudy made = newStudyForUrdf(urdf.toStdString());
    QCOMPARE(w.document()->study().problem.timing.step_duration_s,
             made.scaled.study.problem.timing.step_duration_s);
    QVERIFY(w.document()->study().biped.locked_joints == made.scaled.study.biped.locked_joints);
    QCOMPARE(w.document()->study().biped.locked_joints.size(), std::size_t{11});
    // A URDF the analysis refuses: the message, and nothing changes or is written.
    const QString bad = tmp_.filePath("made/three_joints.urdf");
    writeText(bad,
              R"(<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute">
      <parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>)");
    {
      DialogAnswerer ok;
      dropFile(w, bad);
      QCOMPARE(ok.titles.value(0), QStringLiteral("Cannot make a study for the URDF"));
      QVERIFY2(ok.texts.value(0).contains("three_joints.urdf"), qPrintable(ok.texts.value(0)));
    }
    QCOMPARE(w.document()->path(), QFileInfo(target).absoluteFilePath());
    QCOMPARE(QDir(tmp_.filePath("made")).entryList(QDir::Files).size(),
             2);  // the study and the bad URDF
  }

  // The locked joints' postures are edited in the study editor: the model is prepared again
  // with them (the merged inertias move), undo puts them back, a posture outside its range is
  // refused with the key, and one arm moved alone takes its mirror with it (the half step needs
  // a mirror-symmetric robot).
  void lockedPosturesAreEditedWithUndoAndKeepTheRobotSymmetric() {
    MainWindow w(fresh(QStringLiteral(GAITSTUDIO_RESOURCES_DIR) + "/studies/atlas10.json"));
    w.show();
    QTableWidget* t = w.editor()->lockedTable();
    QVERIFY(t->isVisible());
    QCOMPARE(t->rowCount(), 11);
    auto row = [&](const QString& name) {
      for (int i = 0; i < t->rowCount(); ++i) {
        if (t->verticalHeaderItem(i)->text() == name) return i;
      }
      return -1;
    };
    auto trunkCom = [&] { return w.document()->prepared().chain().bodies()[6].p_B_com_m; };
    auto posture = [&](const std::string& joint) {
      for (const LockedJoint& l : w.document()->prepared().biped().locked) {
        if (l.name == joint) return l.value;
      }
      return std::nan("");
    };
    const Eigen::Vector3d com0 = trunkCom();
    // The head nods forward: on the mid-plane, so the robot stays symmetric.
    QVERIFY(row("head_pitch") >= 0);
    t->item(row("head_pitch"), 0)->setText("0.4");
    QVERIFY2(w.editor()->isValid(),
             qPrintable(QStringList(w.editor()->errors().values()).join("; ")));
    QCOMPARE(w.document()->study().biped.locked_joints.at("head_pitch"), 0.4);
    QCOMPARE(posture("head_pitch"), 0.4);
    QVERIFY((trunkCom() - com0).norm() > 1e-4);
    QVERIFY(t->item(row("head_pitch"), 0)->font().bold());
    w.action("actionUndo")->trigger();
    QCOMPARE(posture("head_pitch"), 0.0);
    QVERIFY((trunkCom() - com0).norm() < 1e-12);
    QCOMPARE(t->item(row("head_pitch"), 0)->text(), QStringLiteral("0"));
    // Outside the joint's range: refused, named, the study unchanged.
    t->item(row("waist_yaw"), 0)->setText("2");
    QVERIFY(!w.editor()->isValid());
    const QString why = w.editor()->errors().value("$.model.locked_joints.waist_yaw");
    QVERIFY2(why.contains("waist_yaw posture: 2 is outside the joint's range"), qPrintable(why));
    QVERIFY(!w.document()->study().biped.locked_joints.count("waist_yaw"));
    t->item(row("waist_yaw"), 0)->setText("0");
    QVERIFY(w.editor()->isValid());
    // The left arm forward: the right one follows, one undo step for both.
    const int undo_steps = w.document()->undoStack()->count();
    t->item(row("l_shoulder_pitch"), 0)->setText("-0.5");
    QVERIFY2(w.editor()->isValid(),
             qPrintable(QStringList(w.editor()->errors().values()).join("; ")));
    QCOMPARE(posture("l_shoulder_pitch"), -0.5);
    QCOMPARE(posture("r_shoulder_pitch"), -0.5);  // a pitch axis (y) mirrors to itself
    QCOMPARE(t->item(row("r_shoulder_pitch"), 0)->text(), QStringLiteral("-0.5"));
    QCOMPARE(w.document()->undoStack()->count(), undo_steps + 1);
    t->item(row("l_shoulder_roll"), 0)->setText("0.3");  // a roll axis (x) mirrors to minus
    QVERIFY2(w.editor()->isValid(),
             qPrintable(QStringList(w.editor()->errors().values()).join("; ")));
    QCOMPARE(posture("r_shoulder_roll"), -0.3);
    QVERIFY(w.action("actionRun")->isEnabled());
  }

  // A study whose URDF has placeholder leg limits opens, so that they can be set in the app;
  // a run refuses with the joints and keys named until they are.
  void aStudyWithPlaceholderLimitsOpensAndItsRunWaitsForThem() {
    const QString models = QStringLiteral(GAITSTUDIO_MODELS_DIR) + "/humanoids";
    QFile in(models + "/atlas10_description/urdf/atlas10.urdf");
    QVERIFY(in.open(QIODevice::ReadOnly));
    QString urdf = QString::fromUtf8(in.readAll());
    urdf.replace(R"(velocity="10" effort="40")", R"(velocity="1000" effort="40")");  // both knees
    const QString dir = tmp_.filePath("placeholder");
    QDir().mkpath(dir);
    writeText(dir + "/atlas10.urdf", urdf.toStdString());
    json j =
        json::parse(std::ifstream(std::string(GAITSTUDIO_RESOURCES_DIR) + "/studies/atlas10.json"));
    j["model"]["urdf"] = "atlas10.urdf";
    j["model"]["package_paths"] = json::array({models.toStdString()});
    const QString study = writeStudy(dir + "/study.json", j);
    MainWindow w(fresh(study));
    QCOMPARE(w.document()->path(), QFileInfo(study).absoluteFilePath());  // opened, not refused
    QCOMPARE(w.document()->prepared().unsettledLimits().size(), std::size_t{2});
    QVERIFY2(w.statusBar()->currentMessage().contains("before a run, set the limits"),
             qPrintable(w.statusBar()->currentMessage()));
    QVERIFY(w.statusBar()->currentMessage().contains("l_knee"));
    DialogAnswerer answer;
    QSignalSpy done(&w, &MainWindow::runFinished);
    QVERIFY(w.startOptimise());
    QVERIFY(waitForRun(w, done));
    QVERIFY(QTest::qWaitFor([&] { return !answer.texts.isEmpty(); }, 5000));
    QVERIFY2(answer.texts.last().contains("set $.joints.r_knee.velocity_radps"),
             qPrintable(answer.texts.last()));
    QVERIFY(!w.lastOutcome());
    // Set in the study (the editor's joint table edits these keys), the study prepares to solve.
    for (const char* knee : {"l_knee", "r_knee"}) {
      QCOMPARE(
          w.document()->edit(QStringLiteral("$.joints.%1.velocity_radps").arg(knee), "velocity",
                             [&](Study& s) { s.joints[knee].velocity_radps = 10.0; }),
          QString());
    }
    QVERIFY(PreparedStudy::prepare(w.document()->study(), dir.toStdString())
                ->unsettledLimits()
                .empty());
  }

  void aStudyWhoseModelVanishedFailsToRunWithADialog() {
    // A private copy of the model, removed after the study was opened: the run cannot prepare it.
    const QString dir = tmp_.filePath("vanishing");
    QDir().mkpath(dir + "/meshes");
    const QString src = QFileInfo(GAITSTUDIO_SPEJBL_URDF).absolutePath();
    QVERIFY(QFile::copy(GAITSTUDIO_SPEJBL_URDF, dir + "/spejbl.urdf"));
    for (const QString& m : QDir(src + "/meshes").entryList(QDir::Files))
      QVERIFY(QFile::copy(src + "/meshes/" + m, dir + "/meshes/" + m));
    json j = fastStudyJson();
    j["model"]["urdf"] = "spejbl.urdf";
    const QString study = writeStudy(dir + "/study.json", j);
    MainWindow w(fresh(study));
    QCOMPARE(w.document()->path(), QFileInfo(study).absoluteFilePath());
    QVERIFY(QFile::remove(dir + "/spejbl.urdf"));
    DialogAnswerer answer;
    QSignalSpy done(&w, &MainWindow::runFinished);
    QVERIFY(w.startOptimise());
    QVERIFY(waitForRun(w, done));
    QVERIFY(QTest::qWaitFor([&] { return !answer.texts.isEmpty(); }, 5000));
    QVERIFY2(answer.texts.last().contains("spejbl.urdf"), qPrintable(answer.texts.last()));
    QVERIFY(!w.lastOutcome());  // nothing to show, nothing replaced
    QCOMPARE(w.document()->path(), QFileInfo(study).absoluteFilePath());
    QVERIFY(w.action("actionRun")->isEnabled());
  }

  void openingAnotherStudyAsksBeforeDroppingEdits() {
    const QString other = writeStudy(tmp_.filePath("other.json"), fastStudyJson());
    MainWindow w(fresh());
    const QString first = w.document()->path();
    typeInto(w.editor()->field("$.contact.friction_coefficient"), "0.55");
    {
      DialogAnswerer cancel(QMessageBox::Cancel);
      QVERIFY(!w.openStudy(other));
      QCOMPARE(cancel.titles.value(0), QStringLiteral("Unsaved study"));
      QCOMPARE(w.document()->path(), first);
      QCOMPARE(w.document()->study().problem.contact.friction_coefficient, 0.55);
    }
    {
      DialogAnswerer discard(QMessageBox::Discard);
      QVERIFY(w.openStudy(other));
      QCOMPARE(discard.titles.value(0), QStringLiteral("Unsaved study"));
      QCOMPARE(w.document()->path(), QFileInfo(other).absoluteFilePath());
    }
  }

  void undoAfterSaveAsElsewhereKeepsTheModel() {
    // The bundled study's model path is relative (../../models/…); saving it into another
    // folder must not make undo point it at a URDF that is not there.
    MainWindow w(fresh());
    typeInto(w.editor()->field("$.contact.friction_coefficient"), "0.45");
    QDir().mkpath(tmp_.filePath("deep/er"));
    QVERIFY(w.saveStudyAs(tmp_.filePath("deep/er/s.json")));
    w.action("actionUndo")->trigger();
    QCOMPARE(w.document()->study().problem.contact.friction_coefficient, 0.7);
    QVERIFY(w.editor()->isValid());
    QVERIFY(QFileInfo::exists(QString::fromStdString(
        w.document()->study().resolvedUrdf(w.document()->studyDir().toStdString()))));
    QVERIFY(w.saveStudy());
    MainWindow w2(
        fresh(tmp_.filePath("deep/er/s.json")));  // the file opens: its model path is right
    QCOMPARE(w2.document()->prepared().urdfPath(), w.document()->prepared().urdfPath());
  }

  void aValueRefusedBecauseOfAnotherIsRetriedWhenThatOneChanges() {
    MainWindow w(fresh());
    QTableWidget* t = w.editor()->jointTable();
    const double upper = t->item(3, 1)->text().toDouble();
    t->item(3, 0)->setText(QString::number(upper + 0.2));  // lower above upper: refused
    QVERIFY(!w.editor()->isValid());
    t->item(3, 1)->setText(QString::number(upper + 0.5));  // raise upper: lower now fits
    QVERIFY2(w.editor()->isValid(),
             qPrintable(QStringList(w.editor()->errors().values()).join("; ")));
    const std::string joint = w.document()->prepared().chain().joints()[3].name;
    QCOMPARE(*w.document()->study().joints.at(joint).lower_rad, upper + 0.2);
    QVERIFY(w.action("actionRun")->isEnabled());
  }

  void shortcutsAreTheOnesTheMenusPromise() {
    MainWindow w(fresh());
    QCOMPARE(w.action("actionRun")->shortcut(), QKeySequence(Qt::CTRL | Qt::Key_R));
    QCOMPARE(w.action("actionCancel")->shortcut(), QKeySequence(Qt::Key_Escape));
    QCOMPARE(w.action("actionUndo")->shortcut(), QKeySequence(QKeySequence::Undo));
    QCOMPARE(w.action("actionRedo")->shortcut(), QKeySequence(QKeySequence::Redo));
    QCOMPARE(w.action("actionSave")->shortcut(), QKeySequence(QKeySequence::Save));
  }

  void jointEditsUndoAndOpenUrdfReplacesTheModel() {
    MainWindow w(fresh());
    w.show();
    QTableWidget* t = w.editor()->jointTable();
    const std::string joint = w.document()->prepared().chain().joints()[5].name;
    t->item(5, 3)->setText("1.25");
    QVERIFY(w.document()->study().joints.count(joint));
    w.action("actionUndo")->trigger();
    QVERIFY(!w.document()->study().joints.count(joint));
    QVERIFY(!t->item(5, 3)->font().bold());
    w.action("actionRedo")->trigger();
    QCOMPARE(*w.document()->study().joints.at(joint).effort_Nm, 1.25);
    // File ▸ Open URDF… makes it the study's model (an undoable edit): here the same model
    // by another path, so the overrides of its joints (same names) are kept.
    QVERIFY(w.openUrdf(GAITSTUDIO_SPEJBL_URDF));
    QCOMPARE(QString::fromStdString(w.document()->study().urdf_path),
             QFileInfo(GAITSTUDIO_SPEJBL_URDF).absoluteFilePath());
    QCOMPARE(*w.document()->study().joints.at(joint).effort_Nm, 1.25);
    QVERIFY2(w.statusBar()->currentMessage().contains("kept"),
             qPrintable(w.statusBar()->currentMessage()));
    w.action("actionUndo")->trigger();  // back to the old path, the override still there
    QCOMPARE(*w.document()->study().joints.at(joint).effort_Nm, 1.25);
  }

  // Regression (issue #15, "stale state"): after an edit the old result stayed with no mark
  // and its charts showed the old limits. Now the banner and every chart say it is stale,
  // and undoing the edit makes it current again.
  void aResultIsMarkedStaleAfterAnEditAndCurrentAfterUndo() {
    const QString study = writeStudy(tmp_.filePath("stale.json"), fastStudyJson());
    MainWindow w(fresh(study));
    w.show();
    QVERIFY(w.resultBanner()->isHidden());  // no result, no banner
    QSignalSpy done(&w, &MainWindow::runFinished);
    QVERIFY(w.startOptimise());
    QVERIFY(waitForRun(w, done));
    QVERIFY(w.lastOutcome());
    QVERIFY(!w.resultIsStale());
    QVERIFY(w.resultBanner()->isVisible());
    QVERIFY2(w.resultBanner()->text().contains("run of stale.json"),
             qPrintable(w.resultBanner()->text()));
    QVERIFY(!w.resultBanner()->text().contains("Stale"));
    const QString angles_title = w.resultViews()->jointChart(0)->title();
    QVERIFY2(angles_title.startsWith("Joint angles"), qPrintable(angles_title));
    // An edit: the joint table's effort of one joint.
    w.editor()->jointTable()->item(5, 3)->setText("1.25");
    QVERIFY(w.resultIsStale());
    QVERIFY2(w.resultBanner()->text().contains("Stale"), qPrintable(w.resultBanner()->text()));
    for (int i = 0; i < 3; ++i)
      QVERIFY2(w.resultViews()->jointChart(i)->title().contains("stale"),
               qPrintable(w.resultViews()->jointChart(i)->title()));
    QVERIFY(w.resultViews()->forceChart()->title().contains("stale"));
    QVERIFY(w.resultViews()->jointChart(0)->title().startsWith("Joint angles"));
    QVERIFY(w.resultViews()->summaryHtml().contains("Stale"));
    // The report and exported charts say so too: they are drawn from the same views.
    w.action("actionUndo")->trigger();
    QVERIFY(!w.resultIsStale());
    QVERIFY(!w.resultBanner()->text().contains("Stale"));
    QCOMPARE(w.resultViews()->jointChart(0)->title(), angles_title);
    QVERIFY(!w.resultViews()->summaryHtml().contains("Stale"));
  }

  // Regression: after File ▸ Open URDF the sweep dialog still listed the old model's points,
  // and opening one showed the old gait under the new model's header; an opened sweep point
  // was not labelled as one; Save As left the Study dock's header on the old file name.
  void openUrdfClearsTheSweepAndPointsAndSaveAsSayWhereTheyCameFrom() {
    const QString study = writeStudy(tmp_.filePath("labels.json"), fastStudyJson());
    MainWindow w(fresh(study));
    SweepDialog* dlg = startSweep<MainWindow, SweepDialog>(w, 0.28, 0.30, 0.02);
    QVERIFY(dlg);
    QSignalSpy finished(dlg, &SweepDialog::sweepFinished);
    QVERIFY(finished.wait(120000));
    QVERIFY(QTest::qWaitFor([&] { return !w.runner()->isRunning(); }, 10000));
    QVERIFY(dlg->openGridPoint(1));
    QVERIFY2(w.resultBanner()->text().contains("sweep point 0.3000 m/s"),
             qPrintable(w.resultBanner()->text()));
    QVERIFY2(w.resultBanner()->text().contains("sweep of labels.json"),
             qPrintable(w.resultBanner()->text()));
    QVERIFY(!w.resultIsStale());
    // Another URDF (here the same robot by another path: another model to the study).
    const QString copy = tmp_.filePath("spejbl-copy.urdf");
    QFile::remove(copy);
    QVERIFY(QFile::copy(GAITSTUDIO_SPEJBL_URDF, copy));
    // Its meshes are found relative to the URDF: give the copy the original's folder.
    QDir(tmp_.path()).mkpath("meshes");
    const QDir meshes(QFileInfo(GAITSTUDIO_SPEJBL_URDF).absolutePath() + "/meshes");
    for (const QFileInfo& m : meshes.entryInfoList(QDir::Files))
      QFile::copy(m.absoluteFilePath(), tmp_.filePath("meshes/" + m.fileName()));
    QVERIFY2(w.openUrdf(copy), qPrintable(w.lastError()));
    QVERIFY(!dlg->outcome());
    QCOMPARE(dlg->table()->rowCount(), 0);
    QVERIFY(!dlg->openGridPoint(0));
    QVERIFY(w.lastOutcome());  // still shown, but as another model's
    QVERIFY(w.resultIsStale());
    QVERIFY(w.resultBanner()->text().contains("Stale"));
    // Save As: the Study dock's header names the new file.
    QVERIFY(w.editor()->modelLabel()->text().contains("labels.json"));
    QVERIFY(w.saveStudyAs(tmp_.filePath("renamed.json")));
    QVERIFY2(w.editor()->modelLabel()->text().contains("renamed.json"),
             qPrintable(w.editor()->modelLabel()->text()));
    QVERIFY(!w.editor()->modelLabel()->text().contains("labels.json"));
  }

  // File ▸ Open reads a result file written by the CLI or by an export: the gait is shown
  // with the file named as its source, the study in the editor stays; a broken result file
  // is refused with a dialog and changes nothing.
  void fileOpenShowsAResultFileLabelledWithItsSource() {
    const QString study = writeStudy(tmp_.filePath("result-source.json"), fastStudyJson());
    QString exported = tmp_.filePath("exported-result.json");
    double cost_J = 0;
    {
      MainWindow w(fresh(study));
      QSignalSpy done(&w, &MainWindow::runFinished);
      QVERIFY(w.startOptimise());
      QVERIFY(waitForRun(w, done));
      QVERIFY(w.exportTrajectoriesJson(exported));
      cost_J = w.lastOutcome()->view.cost_J;
    }
    MainWindow w(fresh());  // the paper study in the editor
    const std::string before = studyToJson(w.document()->study());
    QVERIFY2(w.openStudy(exported), qPrintable(w.lastError()));
    QVERIFY(w.lastOutcome());
    QCOMPARE(studyToJson(w.document()->study()), before);
    QVERIFY(std::abs(w.lastOutcome()->view.cost_J - cost_J) <= 1e-9 * std::abs(cost_J));
    QVERIFY2(w.resultBanner()->text().contains("result file"),
             qPrintable(w.resultBanner()->text()));
    QVERIFY(w.resultBanner()->text().contains("exported-result.json"));
    QVERIFY(w.resultIsStale());  // the fast study's result, not the paper study's
    QVERIFY(w.action("actionExportReport")->isEnabled());
    // `gaitstudio RESULT.json`: the window opens with its study, then shows the file.
    {
      MainWindow w2(fresh(exported));
      QVERIFY(QTest::qWaitFor([&] { return w2.lastOutcome() != nullptr; }, 10000));
      QVERIFY(w2.resultBanner()->text().contains("exported-result.json"));
      QVERIFY(w2.document()->path().endsWith("spejbl-paper.json"));
    }
    // A broken one: refused, and the shown result stays.
    std::ifstream exported_in(exported.toStdString());
    json broken = json::parse(exported_in);
    broken["solution"]["parameters"] = json::array({1.0, 2.0});
    DialogAnswerer answer;
    const QString bad = writeText(tmp_.filePath("broken-result.json"), broken.dump());
    QVERIFY(!w.openStudy(bad));
    QVERIFY2(w.lastError().contains("broken-result.json"), qPrintable(w.lastError()));
    QVERIFY(w.resultBanner()->text().contains("exported-result.json"));
    QCOMPARE(studyToJson(w.document()->study()), before);
  }

  // File ▸ Open reads the CLI's sweep.json: the sweep dialog shows it as if it had run here,
  // and a point opens labelled as a point of that file.
  void fileOpenShowsACliSweepInTheSweepDialog() {
    const QString study = writeStudy(tmp_.filePath("cli-sweep.json"), fastStudyJson());
    const QString out = tmp_.filePath("cli-sweep-out");
    const std::string cmd = std::string("'") + GAITSTUDIO_CLI +
                            "' sweep --speeds 0.28:0.30:0.02 --refine 0 --jobs 2 --quiet --out '" +
                            out.toStdString() + "' --study '" + study.toStdString() +
                            "' >/dev/null 2>&1";
    QCOMPARE(std::system(cmd.c_str()), 0);
    MainWindow w(fresh(study));
    QVERIFY2(w.openStudy(out + "/sweep.json"), qPrintable(w.lastError()));
    SweepDialog* dlg = w.sweepDialog();
    QVERIFY(dlg->isVisible());
    QVERIFY(dlg->outcome());
    QCOMPARE(dlg->table()->rowCount(), 2);
    QVERIFY2(dlg->statusLabel()->text().contains("sweep.json"),
             qPrintable(dlg->statusLabel()->text()));
    QVERIFY(!dlg->table()->item(1, 5)->text().isEmpty());  // what limits it, per point
    QVERIFY(dlg->openGridPoint(1));
    QVERIFY(std::abs(w.lastOutcome()->view.speed_mps - 0.30) < 1e-6);
    QVERIFY2(w.resultBanner()->text().contains("sweep point 0.3000 m/s of the sweep file"),
             qPrintable(w.resultBanner()->text()));
    QVERIFY(!w.resultIsStale());  // the study in the editor is that sweep's base study
    // A sweep file whose points have no result file (a sweep stopped before any point could
    // be evaluated): shown, and its points cannot be opened (no crash).
    std::ifstream sweep_in((out + "/sweep.json").toStdString());
    json none = json::parse(sweep_in);
    for (json& p : none["points"]) p["result_file"] = "";
    const QString none_path = writeText(out + "/none.json", none.dump());
    QVERIFY2(w.openStudy(none_path), qPrintable(w.lastError()));
    QCOMPARE(dlg->table()->rowCount(), 2);
    QVERIFY(!dlg->openGridPoint(0));
    QVERIFY(dlg->exportTo(tmp_.filePath("none-export")).isEmpty());
    dlg->close();
  }

  // Issue #15: "the progress chart's J axis is linear, so one spike at 146 flattens the
  // convergence; iteration 2 prints J nan, max viol inf without a word".
  void theProgressPanelUsesLogAxesAndExplainsNonFiniteIterations() {
    ProgressPanel p;
    auto report = [](int it, double J, double viol) {
      IterationReport r;
      r.iteration = it;
      r.evaluation = it;
      r.cost_J = J;
      r.max_violation = viol;
      return r;
    };
    p.addIteration(report(1, 30.0, 0.1));
    p.addIteration(report(2, std::nan(""), std::numeric_limits<double>::infinity()));
    p.addIteration(report(3, 146.0, 1e-3));
    p.addIteration(report(4, 6.385, 1e-11));
    p.flush();
    QVERIFY(p.costAxis()->min() > 0 && p.costAxis()->min() <= 6.385);
    QVERIFY(p.costAxis()->max() >= 146.0);
    QCOMPARE(p.costAxis()->base(), 10.0);
    QCOMPARE(p.costSeries()->count(), 3);  // the non-finite one is not a point of the curve
    QCOMPARE(p.nonFiniteSeries()->count(), 1);
    QCOMPARE(p.nonFiniteSeries()->at(0).x(), 2.0);
    QVERIFY2(p.summaryText().contains("1 iteration (2) tried a point whose J or violation is "
                                      "not finite"),
             qPrintable(p.summaryText()));
    // The panel's figures are the last iterate's, which the summary's (the point returned)
    // need not be: it says so.
    QVERIFY2(p.summaryText().contains("this iterate; the result shows the point returned"),
             qPrintable(p.summaryText()));
    p.addIteration(report(5, std::nan(""), 1.0));
    p.flush();
    QVERIFY2(p.summaryText().contains("J_Γ not finite"), qPrintable(p.summaryText()));
    QVERIFY(p.summaryText().contains("2 iterations (2, 5)"));
    p.clear();
    QCOMPARE(p.nonFiniteSeries()->count(), 0);
  }

  void theWindowLayoutPersists() {
    QByteArray state;
    {
      MainWindow w(MainWindow::Options{});
      w.show();
      auto* dock = w.findChild<QDockWidget*>("ProgressDock");
      QVERIFY(dock);
      dock->hide();
      w.resize(1234, 876);
      QVERIFY(w.close());
    }
    MainWindow w(MainWindow::Options{});
    w.show();
    QVERIFY(!w.findChild<QDockWidget*>("ProgressDock")->isVisible());
    QCOMPARE(w.size(), QSize(1234, 876));
    QSettings().clear();
  }

  void badInputShowsADialogAndKeepsTheStudy() {
    MainWindow w(fresh());
    const QString before_path = w.document()->path();
    const std::string before = studyToJson(w.document()->study());
    DialogAnswerer answer;
    auto expectRefused = [&](bool ok, const QString& must_contain) {
      QVERIFY(!ok);
      QVERIFY2(w.lastError().contains(must_contain), qPrintable(w.lastError()));
      QCOMPARE(w.document()->path(), before_path);
      QCOMPARE(studyToJson(w.document()->study()), before);
    };
    // An unreadable study file (a folder where the file should be), invalid JSON, a wrong value.
    QDir(tmp_.path()).mkpath("folder.json");
    expectRefused(w.openStudy(tmp_.filePath("folder.json")), "not a regular file");
    expectRefused(w.openStudy(writeText(tmp_.filePath("broken.json"), "{ not json")),
                  "not valid JSON");
    json j = paperStudyJson();
    j["contact"]["friction_coefficient"] = -0.7;
    expectRefused(w.openStudy(writeStudy(tmp_.filePath("negative-mu.json"), j)),
                  "$.contact.friction_coefficient");
    expectRefused(w.openStudy(tmp_.filePath("missing.json")), "missing.json");
    // A study naming a URDF that does not exist.
    j = paperStudyJson();
    j["model"]["urdf"] = "no-such-model.urdf";
    expectRefused(w.openStudy(writeStudy(tmp_.filePath("no-model.json"), j)), "no-such-model.urdf");
    // A malformed URDF.
    expectRefused(
        w.openUrdf(writeText(tmp_.filePath("broken.urdf"), "<robot name='x'><link name=")),
        "broken.urdf");
    QVERIFY(answer.texts.size() >= 6);  // every refusal was a dialog
    // (A URDF whose visual meshes are missing is taken since issue #13: loadModelMeshes
    // substitutes inertia-equivalent boxes and the 3D view says so.)
    // A solver failure: a start whose double-support pose is unreachable.
    j = fastStudyJson();
    std::vector<double> guess(43, 0.0);
    guess[36 + 5] = 5.0;  // pelvis 5 m above the sole
    j["initial_guess"] = guess;
    const QString bad_start = writeStudy(tmp_.filePath("bad-start.json"), j);
    QVERIFY2(w.openStudy(bad_start), qPrintable(w.lastError()));
    QSignalSpy done(&w, &MainWindow::runFinished);
    const int dialogs = static_cast<int>(answer.texts.size());
    QVERIFY(w.startOptimise());
    QVERIFY(waitForRun(w, done));
    QVERIFY(QTest::qWaitFor([&] { return answer.texts.size() > dialogs; }, 5000));
    QVERIFY2(answer.titles.last().contains("fail"), qPrintable(answer.titles.last()));
    QVERIFY(!w.runner()->isRunning());
    QVERIFY(w.action("actionRun")->isEnabled());  // usable after the failure
  }
};

QTEST_MAIN(TestMainWindow)
#include "test_main_window.moc"
