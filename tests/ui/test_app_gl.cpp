// The whole app with its 3D view, on a real GL context (xvfb + Mesa llvmpipe, xcb platform):
// solve the paper study, check the 3D tab draws the robot and moves it with the playback time
// (and the charts' cursor follows), and write screenshots of the main window after the solve
// into the build tree (GAITSTUDIO_TEST_OUTPUT_DIR) for reviewers and the docs.

#include <QtTest>

#include <QAction>
#include <QChartView>
#include <QDir>
#include <QDockWidget>
#include <QFileInfo>
#include <QGraphicsTextItem>
#include <QImage>
#include <QPainter>
#include <QScreen>
#include <QScrollArea>
#include <QStatusBar>
#include <QTabWidget>
#include <QTableWidget>
#include <QTemporaryDir>

#include <limits>

#include "run/prepared_study.hpp"
#include "ui/charts/joint_chart.hpp"
#include "ui/charts/sim_charts.hpp"
#include "ui/render/gait_gl_view.hpp"
#include "ui/render/gait_renderer.hpp"
#include "ui/widgets/main_window.hpp"
#include "ui/widgets/result_views.hpp"
#include "ui/widgets/run_history.hpp"
#include "ui/widgets/simulation_dialog.hpp"
#include "ui/widgets/study_document.hpp"
#include "ui/widgets/study_editor.hpp"
#include "ui/widgets/sweep_dialog.hpp"
#include "ui/widgets/trajectory_export_dialog.hpp"
#include "widget_support.hpp"

using namespace gs;
using namespace gs::ui;
using namespace gs::ui::test;

namespace {

/// Pixels that differ between two images of the same size (any channel by more than 8).
int differingPixels(const QImage& a, const QImage& b) {
  if (a.size() != b.size()) return -1;
  const QImage x = a.convertToFormat(QImage::Format_RGB32),
               y = b.convertToFormat(QImage::Format_RGB32);
  int n = 0;
  for (int r = 0; r < x.height(); ++r) {
    const QRgb* p = reinterpret_cast<const QRgb*>(x.constScanLine(r));
    const QRgb* q = reinterpret_cast<const QRgb*>(y.constScanLine(r));
    for (int c = 0; c < x.width(); ++c) {
      if (std::abs(qRed(p[c]) - qRed(q[c])) > 8 || std::abs(qGreen(p[c]) - qGreen(q[c])) > 8 ||
          std::abs(qBlue(p[c]) - qBlue(q[c])) > 8)
        ++n;
    }
  }
  return n;
}

int distinctColours(const QImage& img) {
  QSet<QRgb> seen;
  const QImage x = img.convertToFormat(QImage::Format_RGB32);
  for (int r = 0; r < x.height(); r += 3) {
    for (int c = 0; c < x.width(); c += 3) seen.insert(x.pixel(c, r) & 0xF0F0F0);
  }
  return static_cast<int>(seen.size());
}

}  // namespace

class TestAppGl : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;

 private Q_SLOTS:
  void initTestCase() {
    QVERIFY(tmp_.isValid());
    isolateSettings(tmp_);
    QDir().mkpath(GAITSTUDIO_TEST_OUTPUT_DIR);
    QVERIFY2(ResultViews::openGlAvailable(),
             "no OpenGL 3.3 on this platform: run under xvfb-run with QT_QPA_PLATFORM=xcb");
  }

  void solvesAndPlaysTheGaitIn3dWithScreenshots() {
    MainWindow::Options o;
    o.restore_settings = false;
    MainWindow w(o);
    w.resize(1500, 950);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QSignalSpy done(&w, &MainWindow::runFinished);
    QVERIFY(w.startOptimise());
    QVERIFY(done.wait(120000));
    QVERIFY(w.lastOutcome());
    QCOMPARE(w.lastOutcome()->result->status, SolveStatus::Converged);

    ResultViews* rv = w.resultViews();
    GaitGlView* gl = rv->glView();
    QVERIFY(gl);
    QVERIFY(gl->scene().has_value());
    rv->setCurrentIndex(rv->count() - 1);  // the 3D tab
    QVERIFY(QTest::qWaitFor([&] { return gl->isVisible() && gl->width() > 100; }, 5000));
    gl->setShowLegend(false);  // pixel checks below: the robot and its lines, not the legend
    gl->setTime(0.10);
    QCoreApplication::processEvents();
    const QImage a = gl->grabFramebuffer();
    QVERIFY(gl->renderError().isEmpty());
    QVERIFY2(distinctColours(a) > 20, "the 3D view looks blank");
    gl->setTime(0.45);
    QCoreApplication::processEvents();
    const QImage b = gl->grabFramebuffer();
    QVERIFY2(differingPixels(a, b) > 200, "the robot did not move between t = 0.10 s and 0.45 s");
    // The playback time is the charts' cursor (within the half step).
    QVERIFY(std::abs(rv->jointChart(0)->cursorTime_s() - 0.45) < 1e-12);
    gl->setTime(0.58 + 0.20);  // half step 1: the cursor folds back
    QVERIFY(std::abs(rv->jointChart(0)->cursorTime_s() - 0.20) < 1e-9);

    gl->setShowLegend(true);
    // Screenshots of the main window after the solve, one per result tab.
    const QString out = GAITSTUDIO_TEST_OUTPUT_DIR;
    const QStringList names = {"summary",         "joint-curves", "per-joint",
                               "ground-reaction", "cop",          "3d"};
    gl->setTime(0.29);
    for (int i = 0; i < rv->count() && i < names.size(); ++i) {
      rv->setCurrentIndex(i);
      QTest::qWait(50);
      QImage shot = w.grab().toImage();
      if (names[i] == "3d") {
        // QWidget::grab composes the GL view without its multisampling (the grid's thin lines
        // alias into stripes); draw the view's own framebuffer over it, as the screen shows it.
        QPainter p(&shot);
        p.drawImage(QRect(gl->mapTo(&w, QPoint(0, 0)), gl->size()), gl->grabFramebuffer());
      }
      QVERIFY(!shot.isNull());
      QVERIFY(distinctColours(shot) > 20);
      const QString file = QDir(out).filePath("main-window-" + names[i] + ".png");
      QVERIFY2(shot.save(file), qPrintable(file));
    }
    const QImage frame = gl->grabFramebuffer();
    QVERIFY(frame.save(QDir(out).filePath("main-window-3d-frame.png")));
    // The PDF report of the paper solve (docs/app.md shows its page).
    QVERIFY2(w.exportReport(QDir(out).filePath("report.pdf")), qPrintable(w.lastError()));

    // After an edit the result is stale: the banner and every chart say so.
    w.editor()->jointTable()->item(5, 3)->setText("1.25");
    QVERIFY(w.resultIsStale());
    rv->setCurrentIndex(1);  // joint curves
    QTest::qWait(50);
    const QImage stale = w.grab().toImage();
    QVERIFY(stale.save(QDir(out).filePath("main-window-stale.png")));
    w.action("actionUndo")->trigger();
    QVERIFY(!w.resultIsStale());

    // The velocity sweep dialog after a short sweep (a coarser grid keeps it quick).
    SweepDialog* dlg = startSweep<MainWindow, SweepDialog>(w, 0.10, 0.40, 0.05);
    QVERIFY(dlg);
    QSignalSpy finished(dlg, &SweepDialog::sweepFinished);
    QVERIFY(finished.wait(240000));
    QVERIFY(dlg->outcome());
    QTest::qWait(50);
    const QImage sweep = dlg->grab().toImage();
    QVERIFY(distinctColours(sweep) > 20);
    QVERIFY(sweep.save(QDir(out).filePath("sweep-dialog.png")));

    // Compare runs: T_s 0.58 → 0.50 s solved again, the first run pinned as the reference
    // (dash-dot on the charts), the Runs dock raised.
    typeInto(w.editor()->field("$.timing.step_duration_s"), "0.5");
    QTest::keyClick(w.editor()->field("$.timing.step_duration_s"), Qt::Key_Tab);
    QVERIFY(w.startOptimise());
    QVERIFY(done.wait(120000));
    QCOMPARE(w.runHistory()->records().size(), std::size_t(2));
    w.runHistory()->setReference(0);
    for (QDockWidget* d : w.findChildren<QDockWidget*>()) {
      if (d->objectName() == QLatin1String("RunsDock")) d->raise();
    }
    rv->setCurrentIndex(1);  // joint curves
    QTest::qWait(100);
    QVERIFY(w.grab().save(QDir(out).filePath("main-window-reference.png")));
    rv->setCurrentIndex(0);  // the summary's comparison
    QTest::qWait(100);
    QVERIFY(w.grab().save(QDir(out).filePath("main-window-reference-summary.png")));
    // The 3D view draws the reference as a ghost at the same time; unpinned, it is gone.
    rv->setCurrentIndex(rv->count() - 1);
    QVERIFY(QTest::qWaitFor([&] { return gl->isVisible() && gl->width() > 100; }, 5000));
    gl->setShowLegend(false);  // its "translucent blue" line would differ on its own
    QVERIFY(gl->hasGhost());
    gl->setTime(0.25);
    QVERIFY(gl->frameState().ghost.has_value());
    QCoreApplication::processEvents();
    const QImage with_ghost = gl->grabFramebuffer();
    QVERIFY(with_ghost.save(QDir(out).filePath("main-window-3d-reference.png")));
    // No result shown (another study opened): no ghost walks beside the standing robot; the
    // next result brings it back.
    rv->clearResult();
    QVERIFY(!gl->hasGhost());
    rv->setResult(w.lastOutcome()->view);
    QVERIFY(gl->hasGhost());
    w.runHistory()->setReference(-1);
    QVERIFY(!gl->hasGhost());
    QCoreApplication::processEvents();
    const QImage no_ghost = gl->grabFramebuffer();
    QVERIFY2(differingPixels(with_ghost, no_ghost) > 200,
             "the ghost of the reference is not drawn");
    gl->setShowLegend(true);

    // The 3D view as a simulator's viewer (#15 item 7): keys, the force arrow at the CoP, the
    // CoM trail and past footprints, a PNG sequence of the playback.
    {
      const double T = w.lastOutcome()->view.step_duration_s;
      const double dt = T / (static_cast<double>(w.lastOutcome()->view.t_s.size()) - 1);
      gl->setHalfSteps(3);
      gl->setFocus();
      gl->setTime(0.0);
      QTest::keyClick(gl, Qt::Key_Space);
      QVERIFY(gl->playback()->isPlaying());
      QTest::keyClick(gl, Qt::Key_Space);
      QVERIFY(!gl->playback()->isPlaying());
      QTest::keyClick(gl, Qt::Key_Home);
      QCOMPARE(gl->time_s(), 0.0);
      QTest::keyClick(gl, Qt::Key_Right);
      QTest::keyClick(gl, Qt::Key_Right);
      QVERIFY(std::abs(gl->time_s() - 2 * dt) < 1e-12);
      QTest::keyClick(gl, Qt::Key_Left);
      QVERIFY(std::abs(gl->time_s() - dt) < 1e-12);
      QTest::keyClick(gl, Qt::Key_End);
      QVERIFY(std::abs(gl->time_s() - 3 * T) < 1e-12);
      // In the second step: one past footprint, the trail so far, the force at the CoP.
      gl->setTime(T + 0.4 * T);
      const FrameState f = gl->frameState();
      QCOMPARE(f.footprints_W.size(), std::size_t(1));
      QVERIFY(f.com_trail_W_m.size() > 24);
      QVERIFY(f.F_W_N && f.p_W_cop_m);
      QVERIFY(f.F_W_N->z() > 0.0);
      // The CoP lies in the stance sole (the left one now), on the ground.
      const Eigen::Vector3d cop_S = f.pose.X_W_stance_sole.inverse() * *f.p_W_cop_m;
      QVERIFY(std::abs(cop_S.z()) < 1e-9);
      QVERIFY(cop_S.x() <= 1e-9 && cop_S.x() >= -w.lastOutcome()->view.sole_length_m - 1e-9);
      QVERIFY(std::abs(cop_S.y()) <= 0.5 * w.lastOutcome()->view.sole_width_m + 1e-9);
      // Odd steps are the mirror image: the CoP in the left sole is the sample's with y negated.
      {
        const GaitViewData& gv = w.lastOutcome()->view;
        const std::size_t k = gv.sampleAt(f.pose.t_in_step_s);
        QVERIFY(std::abs(cop_S.x() - gv.cop_S_m[k].x()) < 1e-9);
        QVERIFY(std::abs(cop_S.y() + gv.cop_S_m[k].y()) < 1e-9);
        const Eigen::Vector3d F_S = f.pose.X_W_stance_sole.R_AB.transpose() * *f.F_W_N;
        QVERIFY(std::abs(F_S.y() + gv.force_S_N[k].y()) < 1e-9);
      }
      QCoreApplication::processEvents();
      QVERIFY(gl->grabFramebuffer().save(QDir(out).filePath("main-window-3d-viewer.png")));
      gl->setShowLegend(false);  // the pixel check: the arrow and the trail, not the legend
      QCoreApplication::processEvents();
      const QImage with_extras = gl->grabFramebuffer();
      gl->setShowForces(false);
      gl->setShowTrail(false);
      QVERIFY(!gl->frameState().F_W_N && gl->frameState().com_trail_W_m.empty());
      QCoreApplication::processEvents();
      QVERIFY2(differingPixels(with_extras, gl->grabFramebuffer()) > 100,
               "the force arrow and the trail are not drawn");
      gl->setShowForces(true);
      gl->setShowTrail(true);
      gl->setShowLegend(true);
      // The playback as PNG frames: 3 T_s at 30 fps, all or nothing; the playback left as it was.
      gl->setTime(0.3 * T);
      QTemporaryDir frames;
      const QStringList files = gl->exportFrames(frames.path(), 30.0);
      QCOMPARE(files.size(), static_cast<int>(std::floor(3 * T * 30.0 + 1e-9)) + 1);
      QVERIFY(QFileInfo::exists(files.first()) && QFileInfo::exists(files.last()));
      QVERIFY(files.last().endsWith(
          QStringLiteral("frame-%1.png").arg(files.size(), 4, 10, QChar('0'))));
      QVERIFY(std::abs(gl->time_s() - 0.3 * T) < 1e-12);
      QVERIFY(gl->showLegend());
      QVERIFY_THROWS_EXCEPTION(std::invalid_argument, gl->exportFrames(frames.path(), 0.0));
      QVERIFY_THROWS_EXCEPTION(std::invalid_argument, gl->exportFrames(frames.path(), 1000.0));
      QVERIFY_THROWS_EXCEPTION(std::runtime_error,
                               gl->exportFrames(frames.filePath("no/such/folder"), 5.0));
      QVERIFY(!QFileInfo::exists(frames.filePath("no/such/folder")));
      gl->setHalfSteps(2);
    }

    // Another robot's model while this robot's gait is shown (Show of another study's run
    // loads its model first): the 3D view takes it without an error, and this robot again after.
    {
      const auto atlas =
          PreparedStudy::loadFile(std::string(GAITSTUDIO_RESOURCES_DIR) + "/studies/atlas10.json",
                                  {}, PreparedStudy::Purpose::Edit);
      rv->setModel(*atlas);  // threw "Cannot draw the robot" before
      QVERIFY(gl->scene().has_value());
      QVERIFY(gl->renderError().isEmpty());
      rv->setModel(*w.lastOutcome()->prepared);
      rv->setResult(w.lastOutcome()->view);
      QVERIFY(gl->scene()->hasGait());
    }

    // File ▸ Export ▸ Robot trajectory's dialog, as it opens over a solved gait.
    TrajectoryExportDialog export_dialog(w.lastOutcome()->view.step_duration_s, false, &w);
    export_dialog.show();
    QVERIFY(QTest::qWaitForWindowExposed(&export_dialog));
    const QImage exporting = export_dialog.grab().toImage();
    QVERIFY(distinctColours(exporting) > 5);
    QVERIFY(exporting.save(QDir(out).filePath("trajectory-export-dialog.png")));
    export_dialog.close();
  }

  // Run ▸ Simulate in MuJoCo…: the dialog's 3D view plays the simulated walk with the plan as
  // its ghost. The ghost is the trace's planned trunk and joints; posed from the trunk, it
  // must stand where the app's own multi-step playback of the plan stands (WalkFrames: two
  // independent paths to the same world frame). Writes simulate-dialog.png.
  void simulatesAndPlaysTheWalkWithThePlanAsGhost() {
    if (!simulationAvailable()) QSKIP("this build has no MuJoCo (GAITSTUDIO_WITH_MUJOCO=OFF)");
    MainWindow::Options o;
    o.restore_settings = false;
    MainWindow w(o);
    w.resize(1500, 950);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QSignalSpy solved(&w, &MainWindow::runFinished);
    QVERIFY(w.startOptimise());
    QVERIFY(solved.wait(120000));
    QVERIFY(QTest::qWaitFor([&] { return !w.runner()->isRunning(); }, 10000));
    QVERIFY(w.action("actionSimulate")->isEnabled());
    w.action("actionSimulate")->trigger();
    auto* dlg = w.findChild<SimulationDialog*>();
    QVERIFY(dlg);
    QVERIFY(QTest::qWaitForWindowExposed(dlg));
    GaitGlView* gl = dlg->glView();
    QVERIFY(gl);
    QTest::qWait(50);
    QVERIFY(
        dlg->grab().save(QDir(GAITSTUDIO_TEST_OUTPUT_DIR).filePath("simulate-dialog-empty.png")));
    dlg->setSteps(4);
    QSignalSpy done(dlg, &SimulationDialog::simulationFinished);
    QVERIFY(dlg->start());
    QVERIFY(done.wait(120000));
    QVERIFY(QTest::qWaitFor([&] { return !w.runner()->isRunning(); }, 10000));
    const SimOutcome* sim = dlg->outcome();
    QVERIFY2(sim, qPrintable(dlg->statusLabel()->text()));
    const SimulationTrace& tr = sim->sim->trace;
    QVERIFY(gl->recordedWalk().t_s.size() == tr.t_s.size());
    QVERIFY(gl->hasGhost());

    // At a sample's time: the robot is the trace's, the ghost is the plan the app plays. At
    // t = 0 both read the solve's first sample: the same to rounding. Later, the app's
    // playback interpolates the solve's samples linearly, the trace evaluates the splines:
    // they differ by the interpolation error, well under a millimetre.
    RobotScene plan = *gl->scene();
    plan.setGait(w.lastOutcome()->view);
    auto ghostError = [&](std::size_t k) {
      gl->setTime(tr.t_s[k]);
      const FrameState f = gl->frameState();
      if (!f.ghost) return std::numeric_limits<double>::infinity();
      if ((f.pose.p_W_trunk_m[0] - tr.X_W_trunk[k].p_AB).norm() > 1e-12 ||
          f.pose.stance_is_first_sole != (tr.stance[k] == 0))
        return std::numeric_limits<double>::infinity();
      const RobotPose p = plan.poseAt(tr.t_s[k], 4);
      if (p.half_step != tr.step[k]) return 0.0;  // a footfall's sample: either half step
      double e = (f.ghost->X_W_stance_sole.p_AB - p.X_W_stance_sole.p_AB).norm();
      e = std::max(e, (f.ghost->p_W_com_m - p.p_W_com_m).norm());
      for (std::size_t i = 0; i < p.X_W_visual.size(); ++i)  // link by link
        e = std::max(e, (f.ghost->X_W_visual[i].p_AB - p.X_W_visual[i].p_AB).norm());
      return e;
    };
    const double at_start = ghostError(0);
    QVERIFY2(at_start < 1e-9, qPrintable(QStringLiteral("ghost %1 m off at t = 0").arg(at_start)));
    double worst_m = 0.0;
    for (std::size_t k = 0; k < tr.t_s.size(); k += tr.t_s.size() / 25)
      worst_m = std::max(worst_m, ghostError(k));
    QVERIFY2(worst_m < 1e-3, qPrintable(QStringLiteral("ghost %1 m off the plan").arg(worst_m)));
    // The time cursor is shared: the view's time is the plots'.
    gl->setTime(0.7);
    QCOMPARE(dlg->trackingChart()->cursorTime_s(), 0.7);
    QCOMPARE(dlg->time_s(), 0.7);

    // The screenshot of docs/simulation.md, mid-walk.
    gl->setTime(std::min(1.0, 0.5 * tr.t_s.back()));
    QTest::qWait(100);
    QCoreApplication::processEvents();
    QImage shot = dlg->grab().toImage();
    {
      QPainter p(&shot);  // the GL view's own (multisampled) framebuffer, as the screen shows it
      p.drawImage(QRect(gl->mapTo(dlg, QPoint(0, 0)), gl->size()), gl->grabFramebuffer());
    }
    QVERIFY(gl->renderError().isEmpty());
    QVERIFY(distinctColours(shot) > 20);
    const QString file = QDir(GAITSTUDIO_TEST_OUTPUT_DIR).filePath("simulate-dialog.png");
    QVERIFY2(shot.save(file), qPrintable(file));
    // The contact tab: the CoP and the normal force against the plan.
    auto* tabs = dlg->findChild<QTabWidget*>("simTabs");
    QVERIFY(tabs);
    tabs->setCurrentIndex(1);
    QTest::qWait(100);
    QImage contact = dlg->grab().toImage();
    {
      QPainter p(&contact);
      p.drawImage(QRect(gl->mapTo(dlg, QPoint(0, 0)), gl->size()), gl->grabFramebuffer());
    }
    const QString contact_file =
        QDir(GAITSTUDIO_TEST_OUTPUT_DIR).filePath("simulate-dialog-contact.png");
    QVERIFY2(contact.save(contact_file), qPrintable(contact_file));

    // What a real robot adds: a 5 ms actuator delay (whether the gait survives it is the
    // engine's finding, not this test's; the dialog shows either). Past the recording's end
    // the plan walks on as the app plays it.
    tabs->setCurrentIndex(0);
    dlg->setActuatorDelay_ms(5.0);
    QVERIFY(dlg->start());
    QVERIFY(done.wait(120000));
    QVERIFY(QTest::qWaitFor([&] { return !w.runner()->isRunning(); }, 10000));
    const SimulationReport& delayed = dlg->outcome()->sim->report;
    QCOMPARE(dlg->verdictLabel()->text().startsWith("Fell at"), !delayed.walked_all);
    if (!delayed.walked_all) {
      const double after =
          0.5 * (dlg->outcome()->sim->trace.t_s.back() + 4 * plan.stepDuration_s());
      gl->setTime(after);
      const FrameState f = gl->frameState();
      QVERIFY(f.ghost.has_value());
      QVERIFY((f.ghost->p_W_com_m - plan.poseAt(after, 4).p_W_com_m).norm() < 1e-12);
      gl->setTime(delayed.fall_time_s.value_or(0.0));
    }
    QTest::qWait(100);
    QImage delay_shot = dlg->grab().toImage();
    {
      QPainter p(&delay_shot);
      p.drawImage(QRect(gl->mapTo(dlg, QPoint(0, 0)), gl->size()), gl->grabFramebuffer());
    }
    const QString delay_file =
        QDir(GAITSTUDIO_TEST_OUTPUT_DIR).filePath("simulate-dialog-delay-5ms.png");
    QVERIFY2(delay_shot.save(delay_file), qPrintable(delay_file));
  }

  // The window as it first opens fits the screen it opens on (CTest runs this at 1280x1024,
  // 1366x768 and 1920x1080): the status bar and the right edge are on the screen. Writes
  // main-window-<W>x<H>.png after a solve.
  void theWindowFitsTheScreen() {
    MainWindow::Options o;
    o.restore_settings = false;
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    const QRect avail = w.screen()->availableGeometry();
    QVERIFY2(
        w.frameGeometry().width() <= avail.width() && w.frameGeometry().height() <= avail.height(),
        qPrintable(QStringLiteral("window %1x%2 on a %3x%4 screen")
                       .arg(w.frameGeometry().width())
                       .arg(w.frameGeometry().height())
                       .arg(avail.width())
                       .arg(avail.height())));
    QVERIFY(avail.contains(w.mapToGlobal(w.statusBar()->geometry().bottomRight())));
    QVERIFY(w.statusBar()->isVisible());
    QSignalSpy done(&w, &MainWindow::runFinished);
    QVERIFY(w.startOptimise());
    QVERIFY(done.wait(120000));
    w.resultViews()->setCurrentIndex(1);  // joint curves
    QTest::qWait(100);
    const QString size = QStringLiteral("%1x%2")
                             .arg(w.screen()->geometry().width())
                             .arg(w.screen()->geometry().height());
    const QString file =
        QDir(GAITSTUDIO_TEST_OUTPUT_DIR).filePath(QStringLiteral("main-window-%1.png").arg(size));
    QVERIFY2(w.grab().save(file), qPrintable(file));
    // On this screen no tick label, axis title or chart title is elided ("…"), in the joint
    // curves nor in the per-joint tab (its first rows; the others are the same size).
    auto elided = [](QChartView* view) {
      QStringList bad;
      for (QGraphicsItem* item : view->scene()->items()) {
        auto* t = qgraphicsitem_cast<QGraphicsTextItem*>(item);
        if (!t || !t->isVisible()) continue;
        const QString text = t->toPlainText();
        if (text.contains("...") || text.contains(QChar(0x2026))) bad << text;
      }
      return bad.join(" | ");
    };
    // Laid out and fitted: nothing elided and at least four numeric tick labels (a chart not
    // yet laid out has no labels to elide).
    auto settled = [&](QChartView* view) {
      int numbers = 0;
      for (QGraphicsItem* item : view->scene()->items()) {
        auto* t = qgraphicsitem_cast<QGraphicsTextItem*>(item);
        bool ok = false;
        if (t && t->isVisible()) t->toPlainText().toDouble(&ok);
        numbers += ok;
      }
      return elided(view).isEmpty() && numbers >= 4;
    };
    ResultViews* rv = w.resultViews();
    // (The ticks are spaced from the event loop once a chart is laid out: waited for.)
    for (int k = 0; k < 3; ++k) {
      QTRY_VERIFY2_WITH_TIMEOUT(settled(rv->chartView(k)), qPrintable(elided(rv->chartView(k))),
                                10000);
    }
    rv->setCurrentWidget(rv->perJointArea());
    for (int k = 0; k < 3; ++k) {
      QTRY_VERIFY2_WITH_TIMEOUT(settled(rv->perJointView(0, k)),
                                qPrintable(elided(rv->perJointView(0, k))), 10000);
    }
    const QString per_joint =
        QDir(GAITSTUDIO_TEST_OUTPUT_DIR)
            .filePath(QStringLiteral("main-window-per-joint-%1.png").arg(size));
    QVERIFY2(w.grab().save(per_joint), qPrintable(per_joint));
  }
};

QTEST_MAIN(TestAppGl)
#include "test_app_gl.moc"
