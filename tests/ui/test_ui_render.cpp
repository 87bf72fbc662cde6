// The renderer under Mesa llvmpipe (xvfb-run, xcb): offscreen frames are not blank, the robot
// stands the right way up (feet below the torso in the image), moves between two playback
// times, the stick figure toggle changes pixels; GaitGlView renders in a window and plays.
// PNGs land in GAITSTUDIO_TEST_OUTPUT_DIR for a reviewer.

#include <QtTest>

#include <QDir>
#include <QImage>
#include <QSlider>
#include <QToolButton>
#include <QVBoxLayout>

#include "render_fixtures.hpp"
#include "ui/render/gait_gl_view.hpp"
#include "ui/render/offscreen.hpp"
#include "ui_fixtures.hpp"

using namespace gs;
using namespace gs::ui;

namespace {

const QSize kSize(480, 360);

using test::paperScene;

FrameState frameAt(double t_s, int half_steps = 2) {
  FrameState f;
  f.pose = paperScene().poseAt(t_s, half_steps);
  f.sole_length_m = test::solvedPaper().view.sole_length_m;
  f.sole_width_m = test::solvedPaper().view.sole_width_m;
  f.ground_extent_W_m = paperScene().playbackBounds(half_steps);
  f.show_stick_figure = false;
  return f;
}

Camera framedCamera() {
  Camera c;
  c.frame(paperScene().playbackBounds(1), double(kSize.width()) / kSize.height());
  return c;
}

/// Pixels where a and b differ by more than `tol` in any channel.
int differingPixels(const QImage& a, const QImage& b, int tol = 8) {
  int n = 0;
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) {
      const QRgb p = a.pixel(x, y), q = b.pixel(x, y);
      if (std::abs(qRed(p) - qRed(q)) > tol || std::abs(qGreen(p) - qGreen(q)) > tol ||
          std::abs(qBlue(p) - qBlue(q)) > tol) {
        ++n;
      }
    }
  }
  return n;
}

/// Mean image row (y down) of the pixels whose hue is within ±`dh` degrees of `hue` and that
/// are saturated (the URDF colours: foot orange ≈ 28°, torso blue ≈ 218°); -1 if none.
double meanRowOfHue(const QImage& img, int hue, int dh, int* count) {
  double sum = 0.0;
  *count = 0;
  for (int y = 0; y < img.height(); ++y) {
    for (int x = 0; x < img.width(); ++x) {
      const QColor c = QColor::fromRgb(img.pixel(x, y));
      if (c.hsvSaturation() < 110 || c.value() < 40) continue;
      int d = std::abs(c.hsvHue() - hue);
      d = std::min(d, 360 - d);
      if (d <= dh) {
        sum += y;
        ++*count;
      }
    }
  }
  return *count ? sum / *count : -1.0;
}

QString outputPath(const QString& name) {
  QDir().mkpath(QStringLiteral(GAITSTUDIO_TEST_OUTPUT_DIR));
  return QStringLiteral(GAITSTUDIO_TEST_OUTPUT_DIR) + "/" + name;
}

}  // namespace

class TestRender : public QObject {
  Q_OBJECT
  std::unique_ptr<OffscreenRenderer> r_;

 private Q_SLOTS:
  void initTestCase() {
    r_ = std::make_unique<OffscreenRenderer>(paperScene().visuals(), kSize, 4);
    qInfo("%s", qPrintable(r_->glDescription()));
  }
  void cleanupTestCase() {
    QCOMPARE(r_->firstGlError(), 0u);
    r_.reset();
  }

  void frameIsNotBlankAndIsSaved() {
    const QImage robot = r_->render(framedCamera(), frameAt(0.2));
    FrameState empty = frameAt(0.2);
    empty.show_meshes = false;
    empty.show_support_polygon = false;
    const QImage ground = r_->render(framedCamera(), empty);
    QCOMPARE(robot.size(), kSize);
    const int robot_px = differingPixels(robot, ground);
    qInfo("robot covers %d of %d pixels", robot_px, kSize.width() * kSize.height());
    QVERIFY(robot_px > 0.03 * kSize.width() * kSize.height());
    QVERIFY(robot.save(outputPath("render-paper-t0.20.png")));
    FrameState with_stick = frameAt(0.2);
    with_stick.show_stick_figure = true;
    QVERIFY(
        r_->render(framedCamera(), with_stick).save(outputPath("render-paper-t0.20-stick.png")));
  }

  // Feet (orange) lower in the image than the torso (blue): the head side is up, from the
  // side, from the front and from above-behind.
  void robotStandsTheRightWayUp() {
    for (double yaw : {-1.1, -1.5708, 0.0, 2.5}) {
      Camera c = framedCamera();
      c.yaw_rad = yaw;
      FrameState f = frameAt(0.1);
      f.show_grid = false;
      f.show_support_polygon = false;
      const QImage img = r_->render(c, f);
      int n_foot = 0, n_torso = 0;
      const double y_foot = meanRowOfHue(img, 28, 12, &n_foot);
      const double y_torso = meanRowOfHue(img, 218, 12, &n_torso);
      qInfo("yaw %.2f: feet at row %.1f (%d px), torso at row %.1f (%d px)", yaw, y_foot, n_foot,
            y_torso, n_torso);
      QVERIFY(n_foot > 50);
      QVERIFY(n_torso > 50);
      QVERIFY(y_foot > y_torso + 0.15 * kSize.height());
    }
  }

  void robotMovesBetweenTwoTimes() {
    FrameState a = frameAt(0.05), b = frameAt(0.35);
    a.show_grid = b.show_grid = false;
    a.show_support_polygon = b.show_support_polygon = false;
    const QImage ia = r_->render(framedCamera(), a), ib = r_->render(framedCamera(), b);
    QVERIFY(differingPixels(ia, ib) > 500);
    // The same time twice is the same image: the differences are the motion, not noise.
    QCOMPARE(differingPixels(ia, r_->render(framedCamera(), a), 0), 0);
    // The second half step happens further along +x (to the right at yaw -π/2).
    Camera side = framedCamera();
    side.yaw_rad = -1.5708;
    side.distance_m *= 1.6;
    FrameState late = frameAt(1.2 * test::solvedPaper().view.step_duration_s, 4);
    FrameState early = frameAt(0.0, 4);
    for (FrameState* f : {&early, &late}) f->show_grid = f->show_support_polygon = false;
    auto meanColumn = [](const QImage& img) {
      double sum = 0;
      int n = 0;
      for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x)
          if (QColor::fromRgb(img.pixel(x, y)).hsvSaturation() > 110) sum += x, ++n;
      return n ? sum / n : -1.0;
    };
    const QImage img_late = r_->render(side, late);
    const double x_early = meanColumn(r_->render(side, early)), x_late = meanColumn(img_late);
    FrameState shown = late;
    shown.show_grid = shown.show_support_polygon = shown.show_stick_figure = true;
    QVERIFY(r_->render(side, shown).save(outputPath("render-paper-half-step-1-side.png")));
    qInfo("robot's mean column: %.1f at t = 0, %.1f in half step 1", x_early, x_late);
    QVERIFY(x_late > x_early + 5);
  }

  void stickFigureToggleChangesPixels() {
    FrameState off = frameAt(0.2), on = frameAt(0.2);
    on.show_stick_figure = true;
    QVERIFY(differingPixels(r_->render(framedCamera(), off), r_->render(framedCamera(), on)) > 200);
    // On top of the meshes: without meshes the figure is drawn too.
    off.show_meshes = on.show_meshes = false;
    QVERIFY(differingPixels(r_->render(framedCamera(), off), r_->render(framedCamera(), on)) > 200);
  }

  void oneShotRenderOffscreen() {
    const QImage img =
        renderOffscreen(paperScene().visuals(), QSize(160, 120), framedCamera(), frameAt(0.0), 0);
    QCOMPARE(img.size(), QSize(160, 120));
    QVERIFY(img.pixel(0, 0) != img.pixel(80, 60) || img.pixel(80, 40) != img.pixel(0, 0));
  }

  void glViewRendersInAWindowAndPlays() {
    QWidget window;
    auto* layout = new QVBoxLayout(&window);
    auto* view = new GaitGlView(&window);
    view->setScene(RobotScene::load(test::solvedPaper().prepared->model()));
    view->setGait(test::solvedPaper().view);
    auto* bar = new GaitPlaybackBar(view, &window);
    layout->addWidget(view, 1);
    layout->addWidget(bar);
    window.resize(640, 520);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    const QImage first = view->grabFramebuffer();
    QVERIFY2(view->renderError().isEmpty(), qPrintable(view->renderError()));
    QVERIFY(!first.isNull());
    qInfo("widget: %s, %dx%d", qPrintable(view->glDescription()), first.width(), first.height());
    int distinct = 0;
    const QRgb corner = first.pixel(2, 2);
    for (int y = 0; y < first.height(); y += 4)
      for (int x = 0; x < first.width(); x += 4) distinct += first.pixel(x, y) != corner;
    QVERIFY(distinct > 100);
    QVERIFY(first.save(outputPath("glview.png")));

    // Playback: the bar's slider sets the time, the signal reports it, the frame changes.
    QSignalSpy times(view, &GaitGlView::timeChanged);
    bar->timeSlider()->setValue(500);
    QCOMPARE(times.count(), 1);
    QVERIFY(std::abs(view->time_s() - 0.5 * view->playback()->duration_s()) < 1e-9);
    const QImage mid = view->grabFramebuffer();
    QVERIFY(differingPixels(first, mid) > 200);

    view->setShowStickFigure(true);
    QVERIFY(differingPixels(mid, view->grabFramebuffer()) > 100);

    // Mouse: orbit and zoom change the camera.
    const Camera before = view->camera();
    QTest::mousePress(view, Qt::LeftButton, {}, QPoint(100, 100));
    QMouseEvent move(QEvent::MouseMove, QPointF(160, 120), view->mapToGlobal(QPointF(160, 120)),
                     Qt::LeftButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(view, &move);
    QTest::mouseRelease(view, Qt::LeftButton, {}, QPoint(160, 120));
    QVERIFY(view->camera().yaw_rad != before.yaw_rad);
    QVERIFY(view->camera().pitch_rad != before.pitch_rad);

    view->setTime(0.0);
    times.clear();
    view->setLoop(false);
    bar->playButton()->click();
    QVERIFY(view->playback()->isPlaying());
    QTRY_VERIFY_WITH_TIMEOUT(times.count() >= 3, 5000);
    view->pause();
    QVERIFY(view->time_s() > 0.0);
    QVERIFY(view->renderError().isEmpty());
  }
};

QTEST_MAIN(TestRender)
#include "test_ui_render.moc"
