// The app under hostile conditions, through its real widgets, menus and worker thread on the
// offscreen platform: closing while a sweep is in flight; cancel pressed fifty times in a row
// (for a run and for a sweep) and racing a run's natural end; opening another study during a
// run (File ▸ Open…, Open Recent, drag-and-drop); exports and saves into a read-only folder
// and onto a full disk (tmpfs mounts, which need root: skipped, saying so, without it); and a
// run the solver cannot start. Each ends with a clear message, nothing partial on disk, the
// current study unchanged, and the app still usable.

#include <QtTest>

#include <QAction>
#include <QDir>
#include <QElapsedTimer>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMimeData>
#include <QPushButton>
#include <QStatusBar>
#include <QTableWidget>
#include <QThread>

#include <algorithm>

#include "io/study.hpp"
#include "run/result.hpp"
#include "ui/widgets/engine_runner.hpp"
#include "ui/widgets/main_window.hpp"
#include "ui/widgets/progress_panel.hpp"
#include "ui/widgets/result_views.hpp"
#include "ui/widgets/study_document.hpp"
#include "ui/widgets/study_editor.hpp"
#include "ui/widgets/sweep_dialog.hpp"
#include "widget_support.hpp"

using namespace gs;
using namespace gs::ui;
using namespace gs::ui::test;

namespace {

// Sanitizer builds run the solver several times slower; their time bounds are this much wider.
#ifdef GAITSTUDIO_SANITIZER_BUILD
constexpr int kSlowdown = 15;
#else
constexpr int kSlowdown = 1;
#endif

/// Waits for the `count`-th runFinished and for the runner to be idle again.
bool waitForRuns(MainWindow& w, QSignalSpy& done, int count, int timeout_ms = 120000 * kSlowdown) {
  return QTest::qWaitFor([&] { return done.count() >= count && !w.runner()->isRunning(); },
                         timeout_ms);
}

SolveOutcome outcomeAt(const QSignalSpy& done, int i) {
  return done.at(i).first().value<SolveOutcome>();
}

/// The paper study with a finer grid: a solve of several seconds, long enough to be caught
/// in flight by a few dialogs (it is cancelled, never run to its end).
json slowStudyJson() {
  json j = paperStudyJson();
  j["timing"]["samples"] = 150;
  return j;
}

QByteArray slurp(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

qint64 pageRounded(qint64 bytes) {
  return (bytes + 4095) / 4096 * 4096;
}

}  // namespace

class TestAppHostile : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  QString fast_study_;
  SolveOutcome fast_;  // the fast study solved once: the result the export tests write
  int mounts_ = 0;

 private Q_SLOTS:
  void initTestCase() {
    QVERIFY(tmp_.isValid());
    isolateSettings(tmp_);
    fast_study_ = writeStudy(tmp_.filePath("fast.json"), fastStudyJson());
    std::shared_ptr<const PreparedStudy> prepared =
        PreparedStudy::loadFile(fast_study_.toStdString());
    auto result = std::make_shared<SolveResult>(solveGait(prepared->chain(), prepared->problem(),
                                                          prepared->startingPoint(),
                                                          prepared->study().solver));
    QCOMPARE(result->status, SolveStatus::Converged);
    fast_.view = GaitViewData::from(*prepared, *result);
    fast_.prepared = prepared;
    fast_.result = result;
  }

  // --- closing ------------------------------------------------------------------------------

  void closingDuringASweepCancelsJoinsAndSavesTheSettings() {
    const QString dir = tmp_.filePath("close-sweep");
    QDir().mkpath(dir);
    const QString study = writeStudy(dir + "/study.json", paperStudyJson());
    QSettings().clear();
    MainWindow::Options o;
    o.study_path = study;
    o.restore_settings = true;
    auto* w = new MainWindow(o);
    w->show();
    QSignalSpy ticks(w->runner(), &EngineRunner::sweepProgress);
    SweepDialog* dlg = startSweep<MainWindow, SweepDialog>(*w, 0.10, 0.40, 0.02);
    QVERIFY(dlg);
    QSignalSpy finished(dlg, &SweepDialog::sweepFinished);
    QVERIFY(ticks.wait(120000 * kSlowdown));  // a speed solved: the sweep is well under way
    QVERIFY(w->runner()->isRunning());
    const QStringList before = folderListing(dir);
    QElapsedTimer t;
    t.start();
    QVERIFY(w->close());
    const qint64 close_ms = t.elapsed();
    qInfo("close during a sweep (16 speeds, %d threads) returned after %lld ms",
          QThread::idealThreadCount(), static_cast<long long>(close_ms));
    // close() cancelled the sweep, joined its worker (and the worker's own pool) and handed
    // the cancelled sweep to its dialog before it returned.
    QVERIFY(!w->runner()->isRunning());
    QCOMPARE(finished.count(), 1);
    QVERIFY(dlg->outcome());
    QVERIFY(dlg->outcome()->result->cancelled);
    QVERIFY2(close_ms < 2000 * kSlowdown,
             qPrintable(QStringLiteral("close took %1 ms").arg(close_ms)));
    QCOMPARE(folderListing(dir), before);  // nothing written next to the study, nothing partial
    {
      QSettings s;
      QCOMPARE(s.value("lastStudy").toString(), QFileInfo(study).absoluteFilePath());
      QVERIFY(!s.value("geometry").toByteArray().isEmpty());
      QVERIFY(!s.value("windowState").toByteArray().isEmpty());
    }
    delete w;  // as the app's main() does after close: nothing left to join
    QCoreApplication::processEvents();
    QSettings().clear();
  }

  // --- cancel -------------------------------------------------------------------------------

  void cancelPressedFiftyTimesDuringARunCancelsItOnce() {
    const QString study = writeStudy(tmp_.filePath("cancel-50.json"), paperStudyJson());
    MainWindow w(fresh(study));
    w.show();
    w.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&w));
    QSignalSpy progress(w.runner(), &EngineRunner::solveProgress);
    QSignalSpy done(&w, &MainWindow::runFinished);
    QSignalSpy idle(w.runner(), &EngineRunner::idle);
    QVERIFY(w.startOptimise());
    QVERIFY(progress.wait(60000 * kSlowdown));
    // The first press by its shortcut, as a user would; then the Run menu's action, as fast
    // as the event loop allows (presses after the run ended reach a disabled action).
    QTest::keyClick(&w, Qt::Key_Escape);
    QCOMPARE(w.statusBar()->currentMessage(), QStringLiteral("Cancelling…"));
    for (int i = 1; i < 50; ++i) {
      w.action("actionCancel")->trigger();
      QCoreApplication::processEvents();
    }
    QVERIFY(waitForRuns(w, done, 1));
    QTest::qWait(50);  // anything still queued would arrive now
    QCOMPARE(done.count(), 1);
    QCOMPARE(idle.count(), 1);
    const SolveOutcome o = outcomeAt(done, 0);
    QVERIFY(o.result);
    QCOMPARE(o.result->status, SolveStatus::Cancelled);
    // Back to idle.
    QVERIFY(w.action("actionRun")->isEnabled());
    QVERIFY(!w.action("actionCancel")->isEnabled());
    QVERIFY2(w.progressPanel()->status().startsWith("Cancelled"),
             qPrintable(w.progressPanel()->status()));
    QCOMPARE(w.lastOutcome()->result->status, SolveStatus::Cancelled);
    // The presses are spent: the next run is not cancelled by any of them.
    for (int i = 0; i < 10; ++i) w.action("actionCancel")->trigger();
    typeInto(w.editor()->field("$.timing.samples"), "20");
    QVERIFY(w.startOptimise());
    QVERIFY(waitForRuns(w, done, 2));
    QCOMPARE(done.count(), 2);
    QCOMPARE(outcomeAt(done, 1).result->status, SolveStatus::Converged);
  }

  void cancelPressedFiftyTimesDuringASweepCancelsItOnce() {
    const QString study = writeStudy(tmp_.filePath("cancel-50-sweep.json"), paperStudyJson());
    MainWindow w(fresh(study));
    w.show();
    QSignalSpy ticks(w.runner(), &EngineRunner::sweepProgress);
    QSignalSpy ended(w.runner(), &EngineRunner::sweepFinished);
    QSignalSpy idle(w.runner(), &EngineRunner::idle);
    SweepDialog* dlg = startSweep<MainWindow, SweepDialog>(w, 0.10, 0.40, 0.02);
    QVERIFY(dlg);
    QSignalSpy finished(dlg, &SweepDialog::sweepFinished);
    auto* cancel = dlg->findChild<QPushButton*>("cancelSweep");
    auto* run = dlg->findChild<QPushButton*>("runSweep");
    QVERIFY(cancel && run);
    QVERIFY(ticks.wait(120000 * kSlowdown));
    QVERIFY(cancel->isEnabled());
    for (int i = 0; i < 50; ++i) {
      QTest::mouseClick(cancel, Qt::LeftButton);  // a click on the disabled button does nothing
      QCoreApplication::processEvents();
    }
    QVERIFY(QTest::qWaitFor([&] { return finished.count() >= 1 && !w.runner()->isRunning(); },
                            30000 * kSlowdown));
    QTest::qWait(50);
    QCOMPARE(finished.count(), 1);
    QCOMPARE(ended.count(), 1);
    QCOMPARE(idle.count(), 1);
    QVERIFY(dlg->outcome()->result->cancelled);
    QVERIFY2(dlg->statusLabel()->text().startsWith("Cancelled"),
             qPrintable(dlg->statusLabel()->text()));
    QVERIFY(!cancel->isEnabled());
    QVERIFY(run->isEnabled());
    QVERIFY(w.action("actionRun")->isEnabled());
    QVERIFY(!w.action("actionCancel")->isEnabled());
    // A new sweep (one speed of a coarse grid) runs to its end.
    typeInto(w.editor()->field("$.timing.samples"), "20");
    dlg->setRange(0.30, 0.30, 0.02);
    QTest::mouseClick(run, Qt::LeftButton);
    QVERIFY(w.runner()->isRunning());
    QVERIFY(finished.wait(120000 * kSlowdown));
    QCOMPARE(finished.count(), 2);
    QVERIFY(!dlg->outcome()->result->cancelled);
    QCOMPARE(dlg->table()->rowCount(), 1);
  }

  void cancelAfterTheWorkerEndedButBeforeTheAppKnowsChangesNothing() {
    // The worker has returned and its hand-over is queued, unprocessed: the app still shows
    // the run as in flight and Cancel as enabled. Presses now must not turn the finished run
    // into a cancelled one, nor leave anything behind for the next run.
    MainWindow w(fresh(fast_study_));
    QSignalSpy done(&w, &MainWindow::runFinished);
    QVERIFY(w.startOptimise());
    auto* worker = w.runner()->findChild<QThread*>();
    QVERIFY(worker);
    QElapsedTimer t;
    t.start();
    while (!worker->isFinished() && t.elapsed() < 120000 * kSlowdown)
      QThread::msleep(1);  // no event processing
    QVERIFY(worker->isFinished());
    QVERIFY(w.runner()->isRunning());
    QVERIFY(w.action("actionCancel")->isEnabled());
    for (int i = 0; i < 50; ++i) {
      w.action("actionCancel")->trigger();
      QCoreApplication::processEvents();  // the first one hands the outcome over
    }
    QVERIFY(waitForRuns(w, done, 1));
    QCOMPARE(done.count(), 1);
    QCOMPARE(outcomeAt(done, 0).result->status, SolveStatus::Converged);
    QVERIFY(!w.action("actionCancel")->isEnabled());
    QVERIFY(w.startOptimise());
    QVERIFY(waitForRuns(w, done, 2));
    QCOMPARE(outcomeAt(done, 1).result->status, SolveStatus::Converged);
  }

  void cancelRacingTheNaturalEndOfShortRuns() {
    // Runs of a few evaluations, each cancelled at a different moment across its length (the
    // last ones after its end): every run ends exactly once, as cancelled or as it would have
    // ended, and the app is idle after each.
    json j = fastStudyJson();
    j["solver"]["max_evaluations"] = 12;
    const QString study = writeStudy(tmp_.filePath("short-runs.json"), j);
    MainWindow w(fresh(study));
    QSignalSpy done(&w, &MainWindow::runFinished);
    QElapsedTimer t;
    t.start();
    QVERIFY(w.startOptimise());
    QVERIFY(waitForRuns(w, done, 1));
    const qint64 length_ms = std::max<qint64>(1, t.elapsed());
    const SolveStatus natural = outcomeAt(done, 0).result->status;
    QVERIFY(natural != SolveStatus::Cancelled);
    int cancelled = 0;
    constexpr int kRuns = 16;
    for (int i = 1; i <= kRuns; ++i) {
      QVERIFY(w.startOptimise());
      const qint64 at_ms =
          length_ms * (i - 1) * 5 / (4 * (kRuns - 1));  // 0 … 1.25 × the run's length
      t.restart();
      while (t.elapsed() < at_ms) QCoreApplication::processEvents();
      w.action("actionCancel")->trigger();
      QVERIFY(waitForRuns(w, done, i + 1));
      QCOMPARE(done.count(), i + 1);
      const SolveStatus s = outcomeAt(done, i).result->status;
      QVERIFY2(s == SolveStatus::Cancelled || s == natural, toString(s));
      cancelled += s == SolveStatus::Cancelled;
      QVERIFY(w.action("actionRun")->isEnabled());
      QVERIFY(!w.action("actionCancel")->isEnabled());
    }
    qInfo("%d of %d short runs (%lld ms each) ended cancelled, the others as %s", cancelled, kRuns,
          static_cast<long long>(length_ms), toString(natural));
    QTest::qWait(50);
    QCOMPARE(done.count(), kRuns + 1);
  }

  // --- opening another study during a run -------------------------------------------------

  void openingDuringARunAsksAndDecliningKeepsTheStudyAndTheRun() {
    const QString other = writeStudy(tmp_.filePath("other-during-run.json"), fastStudyJson());
    const QString study = writeStudy(tmp_.filePath("running.json"), slowStudyJson());
    MainWindow w(fresh(study));
    w.show();
    QVERIFY(w.openStudy(other));  // `other` becomes a recent file
    QVERIFY(w.openStudy(study));
    const std::string before = studyToJson(w.document()->study());
    QSignalSpy progress(w.runner(), &EngineRunner::solveProgress);
    QSignalSpy done(&w, &MainWindow::runFinished);
    QVERIFY(w.startOptimise());
    QVERIFY(progress.wait(60000 * kSlowdown));
    DialogAnswerer keep(QMessageBox::No);
    // File ▸ Open Study… (its file dialog answered with the other study).
    QVERIFY(w.action("actionOpenStudy")->isEnabled());
    {
      FileDialogAnswerer pick(other);
      w.action("actionOpenStudy")->trigger();
      QCOMPARE(pick.answered, 1);
    }
    // File ▸ Open Recent ▸ other-during-run.json.
    QAction* recent = nullptr;
    for (QAction* a : w.findChild<QMenu*>("menuRecent")->actions()) {
      if (a->text().startsWith("other-during-run.json")) recent = a;
    }
    QVERIFY(recent);
    recent->trigger();
    // Dropping the study, then a URDF, onto the window.
    dropFile(w, other);
    dropFile(w, GAITSTUDIO_SPEJBL_URDF);
    QCOMPARE(keep.titles.size(), 4);
    for (int i = 0; i < 4; ++i) {
      QCOMPARE(keep.titles[i], QStringLiteral("A run is in progress"));
      QVERIFY2(keep.texts[i].contains(i < 3 ? "other-during-run.json" : "spejbl.urdf"),
               qPrintable(keep.texts[i]));
    }
    // Declined: the study, its model and the run are untouched.
    QCOMPARE(w.document()->path(), QFileInfo(study).absoluteFilePath());
    QCOMPARE(studyToJson(w.document()->study()), before);
    QVERIFY(!w.document()->isModified());
    QVERIFY(w.runner()->isRunning());
    QCOMPARE(done.count(), 0);
    // The run's point lands on its own study.
    w.action("actionCancel")->trigger();
    QVERIFY(waitForRuns(w, done, 1));
    const SolveOutcome o = outcomeAt(done, 0);
    QCOMPARE(o.result->status, SolveStatus::Cancelled);
    QCOMPARE(o.prepared->study().problem.timing.samples, 150);
    QVERIFY(w.lastOutcome());
    QCOMPARE(w.lastOutcome()->prepared->study().problem.timing.samples, 150);
    QCOMPARE(static_cast<int>(w.resultViews()->result().t_s.size()), 150);
  }

  void openingDuringARunStopsTheRunWhenAskedAndDropsItsPoint() {
    const QString other = writeStudy(tmp_.filePath("other-stop.json"), fastStudyJson());
    const QString study = writeStudy(tmp_.filePath("running-stop.json"), slowStudyJson());
    MainWindow w(fresh(study));
    QSignalSpy progress(w.runner(), &EngineRunner::solveProgress);
    QSignalSpy done(&w, &MainWindow::runFinished);
    // With unsaved edits: stop the run, then decline to drop the edits. The run is stopped
    // (its point is shown: the study it belongs to is still open), the study stays.
    typeInto(w.editor()->field("$.contact.friction_coefficient"), "0.65");
    QVERIFY(w.startOptimise());
    QVERIFY(progress.wait(60000 * kSlowdown));
    {
      DialogAnswerer answers({QMessageBox::Yes, QMessageBox::Cancel});
      QVERIFY(!w.openStudy(other));
      QCOMPARE(answers.titles, QStringList({"A run is in progress", "Unsaved study"}));
    }
    QCOMPARE(done.count(), 1);  // handed over before the question about the edits
    QCOMPARE(outcomeAt(done, 0).result->status, SolveStatus::Cancelled);
    QVERIFY(!w.runner()->isRunning());
    QCOMPARE(w.document()->path(), QFileInfo(study).absoluteFilePath());
    QVERIFY(w.document()->isModified());
    QCOMPARE(w.document()->study().problem.contact.friction_coefficient, 0.65);
    QVERIFY(w.lastOutcome());
    QCOMPARE(w.lastOutcome()->prepared->study().problem.contact.friction_coefficient, 0.65);
    // Again, and this time open the other study: the stopped run's point is not the other
    // study's, so nothing is shown and nothing can be exported until it runs.
    progress.clear();
    QVERIFY(w.startOptimise());
    QVERIFY(progress.wait(60000 * kSlowdown));
    {
      DialogAnswerer answers({QMessageBox::Yes, QMessageBox::Discard});
      QVERIFY(w.openStudy(other));
      QCOMPARE(answers.titles, QStringList({"A run is in progress", "Unsaved study"}));
    }
    QCOMPARE(done.count(), 2);
    QCOMPARE(outcomeAt(done, 1).result->status, SolveStatus::Cancelled);
    QCOMPARE(w.document()->path(), QFileInfo(other).absoluteFilePath());
    QVERIFY(!w.lastOutcome());
    QVERIFY(w.resultViews()->result().empty());
    QVERIFY(!w.action("actionExportCsv")->isEnabled());
    QVERIFY(!w.action("actionExportReport")->isEnabled());
    QCOMPARE(w.progressPanel()->iterationsShown(), 0);
    // The other study runs, and its result is its own.
    QVERIFY(w.startOptimise());
    QVERIFY(waitForRuns(w, done, 3));
    QCOMPARE(w.lastOutcome()->result->status, SolveStatus::Converged);
    QCOMPARE(w.lastOutcome()->prepared->study().problem.timing.samples, 20);
  }

  void openingDuringASweepStopsItAndClearsItsPoints() {
    const QString other = writeStudy(tmp_.filePath("other-sweep.json"), fastStudyJson());
    const QString study = writeStudy(tmp_.filePath("sweeping.json"), paperStudyJson());
    MainWindow w(fresh(study));
    QSignalSpy ticks(w.runner(), &EngineRunner::sweepProgress);
    SweepDialog* dlg = startSweep<MainWindow, SweepDialog>(w, 0.10, 0.40, 0.02);
    QVERIFY(dlg);
    QSignalSpy finished(dlg, &SweepDialog::sweepFinished);
    QVERIFY(ticks.wait(120000 * kSlowdown));
    {
      DialogAnswerer no(QMessageBox::No);
      QVERIFY(!w.openStudy(other));
      QCOMPARE(no.titles, QStringList({"A run is in progress"}));
      QVERIFY(w.runner()->isRunning());
      QCOMPARE(w.document()->path(), QFileInfo(study).absoluteFilePath());
    }
    {
      DialogAnswerer yes(QMessageBox::Yes);
      QVERIFY(w.openStudy(other));
      QCOMPARE(yes.titles, QStringList({"A run is in progress"}));
    }
    QCOMPARE(finished.count(), 1);
    QVERIFY(!w.runner()->isRunning());
    QCOMPARE(w.document()->path(), QFileInfo(other).absoluteFilePath());
    // The cancelled sweep was the old study's: its table, chart and points are gone.
    QVERIFY(!dlg->outcome());
    QCOMPARE(dlg->table()->rowCount(), 0);
    QVERIFY(!dlg->chartView());
    QVERIFY(!dlg->openGridPoint(0));
    QVERIFY(!w.lastOutcome());
  }

  // --- read-only folders and full disks -----------------------------------------------------

  void writesOntoAReadOnlyOrFullFileSystemFailCleanly_data() {
    QTest::addColumn<QString>("what");
    QTest::addColumn<bool>("full");
    for (const char* what : {"csv", "json", "png", "svg", "pdf", "report", "save-as", "save"}) {
      QTest::newRow(qPrintable(QStringLiteral("%1, read-only").arg(what)))
          << QString(what) << false;
      QTest::newRow(qPrintable(QStringLiteral("%1, full disk").arg(what))) << QString(what) << true;
    }
  }

  void writesOntoAReadOnlyOrFullFileSystemFailCleanly() {
    QFETCH(QString, what);
    QFETCH(bool, full);
    const int n = ++mounts_;
    const QString dir = tmp_.filePath(QStringLiteral("mount-%1").arg(n));
    TmpfsMount mount(dir, "4m");
    if (!mount.ok()) QSKIP(qPrintable(mount.why()));
    const bool save = what == "save" || what == "save-as";
    // "save" writes the study over its own file, so it lives on the mount (written there
    // before the file system turns read-only or full).
    const QString study =
        what == "save" ? writeStudy(dir + "/study.json", fastStudyJson()) : fast_study_;
    MainWindow w(fresh(study));
    w.showOutcome(fast_);
    QVERIFY(w.action("actionExportCsv")->isEnabled());

    // One write of `what` into `folder`; the path it names (a file, or the charts' folder).
    auto write = [&](const QString& folder, bool& ok) -> QString {
      QString target = folder;
      if (what == "csv") {
        target += "/samples.csv";
        ok = w.exportTrajectoriesCsv(target);
      } else if (what == "json") {
        target += "/result.json";
        ok = w.exportTrajectoriesJson(target);
      } else if (what == "report") {
        target += "/report.pdf";
        ok = w.exportReport(target);
      } else if (what == "save-as") {
        target += "/saved.json";
        ok = w.saveStudyAs(target);
      } else if (what == "save") {
        target = w.document()->path();
        ok = w.saveStudy();
      } else {
        ok = w.exportCharts(folder, what);  // png, svg, pdf: every chart into the folder
      }
      return target;
    };
    // What the write would put on disk, measured by writing it into a good folder first (a
    // study save is measured from its JSON: writing it would change the document's path).
    qint64 first_file = 0, total = 0;
    if (save) {
      first_file = total = static_cast<qint64>(studyToJson(w.document()->study()).size());
    } else {
      const QString probe = tmp_.filePath(QStringLiteral("probe-%1").arg(n));
      QDir().mkpath(probe);
      bool ok = false;
      write(probe, ok);
      QVERIFY2(ok, qPrintable(w.lastError()));
      const QStringList files = folderListing(probe);
      QVERIFY(!files.isEmpty());
      // The charts are written in chartNames() order.
      const QString first =
          files.size() == 1 ? files.first() : ResultViews::chartNames().first() + "." + what;
      QVERIFY2(files.contains(first), qPrintable(files.join(", ")));
      first_file = QFileInfo(probe + "/" + first).size();
      for (const QString& f : files) total += QFileInfo(probe + "/" + f).size();
    }

    QString reason;
    if (full) {
      // Room for one page: the write runs out of space part-way (a file smaller than a page,
      // as a study is, fails at its first page). The charts get room for the first chart and
      // one page more: the first is complete when the second runs out of space, and the
      // group's clean-up must remove both.
      const bool charts = what == "png" || what == "svg" || what == "pdf";
      const qint64 leave = charts ? pageRounded(first_file) + 4096 : (total > 4096 ? 4096 : 0);
      QVERIFY2(total > leave,
               qPrintable(QStringLiteral("%1 bytes fit into %2").arg(total).arg(leave)));
      QVERIFY(mount.fillLeaving(leave));
      reason = QString::fromLocal8Bit(std::strerror(ENOSPC));  // "No space left on device"
    } else {
      QVERIFY2(mount.remountReadOnly(), qPrintable(mount.why()));
      reason = QString::fromLocal8Bit(std::strerror(EROFS));  // "Read-only file system"
    }
    typeInto(w.editor()->field("$.contact.friction_coefficient"), "0.65");  // unsaved edits
    QVERIFY(w.document()->isModified());
    const QString path_before = w.document()->path();
    const std::string study_before = studyToJson(w.document()->study());
    const QStringList files_before = folderListing(dir);
    const QByteArray file_before = what == "save" ? slurp(study) : QByteArray();
    const qint64 free_before = mount.freeBytes();

    DialogAnswerer answer;
    bool ok = true;
    const QString target = write(dir, ok);
    QVERIFY(!ok);
    QCOMPARE(answer.texts.size(), 1);
    QVERIFY2(answer.texts[0].contains(target), qPrintable(answer.texts[0]));
    QVERIFY2(answer.texts[0].contains(reason), qPrintable(answer.texts[0]));
    QCOMPARE(w.lastError(), answer.texts[0]);
    // Nothing partial and no temporary left; on the full disk, no space held either.
    QCOMPARE(folderListing(dir), files_before);
    QCOMPARE(mount.freeBytes(), free_before);
    if (what == "save") QCOMPARE(slurp(study), file_before);  // the old file, whole
    // The study and its unsaved state are unchanged.
    QCOMPARE(w.document()->path(), path_before);
    QCOMPARE(studyToJson(w.document()->study()), study_before);
    QVERIFY(w.document()->isModified());
    QVERIFY(w.isWindowModified());
    QVERIFY(w.lastOutcome());

    // Still usable: the same write into a good folder works.
    const QString good = tmp_.filePath(QStringLiteral("good-%1").arg(n));
    QDir().mkpath(good);
    if (what == "save") {
      QVERIFY2(w.saveStudyAs(good + "/study.json"), qPrintable(w.lastError()));
    } else {
      bool good_ok = false;
      write(good, good_ok);
      QVERIFY2(good_ok, qPrintable(w.lastError()));
    }
    QCOMPARE(answer.texts.size(), 1);  // no dialog this time
    QVERIFY(!folderListing(good).isEmpty());
    if (save) QVERIFY(!w.document()->isModified());
  }

  // --- solver trouble -------------------------------------------------------------------------

  void aRunTheSolverCannotStartEndsFailedWithItsReasonAndTheAppStaysUsable() {
    // A start whose double-support pose is unreachable (the pelvis 5 m above the sole).
    json j = fastStudyJson();
    std::vector<double> guess(43, 0.0);
    guess[36 + 5] = 5.0;
    j["initial_guess"] = guess;
    const QString study = writeStudy(tmp_.filePath("unreachable-start.json"), j);
    MainWindow w(fresh(study));
    DialogAnswerer answer;
    QSignalSpy done(&w, &MainWindow::runFinished);
    auto reasonOf = [](const SolveOutcome& o) {
      return o.result ? QString::fromStdString(o.result->message) : o.error;
    };
    for (int attempt = 1; attempt <= 2;
         ++attempt) {  // a second run after an edit fails the same way
      if (attempt == 2) typeInto(w.editor()->field("$.contact.friction_coefficient"), "0.6");
      QVERIFY(w.startOptimise());
      QVERIFY(waitForRuns(w, done, attempt));
      const SolveOutcome o = outcomeAt(done, attempt - 1);
      // Failed: either no result at all (the start could not be evaluated) or a result marked
      // failed; either way with its reason, shown in a dialog and in the progress panel.
      QVERIFY(!o.result || o.result->status == SolveStatus::Failed);
      const QString reason = reasonOf(o);
      QVERIFY2(!reason.trimmed().isEmpty(), "a failed run without a reason");
      QVERIFY(QTest::qWaitFor([&] { return answer.texts.size() >= attempt; }, 5000));
      QVERIFY2(answer.titles.last().contains("fail"), qPrintable(answer.titles.last()));
      QVERIFY2(answer.texts.last().contains(reason), qPrintable(answer.texts.last()));
      QVERIFY2(w.progressPanel()->status().contains(reason),
               qPrintable(w.progressPanel()->status()));
      QVERIFY(!w.runner()->isRunning());
      QVERIFY(w.action("actionRun")->isEnabled());
      QCOMPARE(w.document()->path(), QFileInfo(study).absoluteFilePath());
    }
    QCOMPARE(reasonOf(outcomeAt(done, 0)), reasonOf(outcomeAt(done, 1)));
    // Another segment count drops the start (its size depends on n): the study now solves,
    // and its result exports.
    QVERIFY(w.document()->study().initial_guess);
    typeInto(w.editor()->field("$.timing.segments"), "4");
    QVERIFY(!w.document()->study().initial_guess);
    QVERIFY(w.startOptimise());
    QVERIFY(waitForRuns(w, done, 3));
    QVERIFY(w.lastOutcome());
    QVERIFY2(w.lastOutcome()->result->status != SolveStatus::Failed,
             w.lastOutcome()->result->message.c_str());
    QVERIFY2(w.exportTrajectoriesCsv(tmp_.filePath("after-failure.csv")),
             qPrintable(w.lastError()));
    QVERIFY(QFileInfo(tmp_.filePath("after-failure.csv")).size() > 0);
  }
};

QTEST_MAIN(TestAppHostile)
#include "test_app_hostile.moc"
