#include "ui/render/gait_gl_view.hpp"

#include <cmath>
#include <exception>

#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QPainter>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>
#include <QStyle>
#include <QToolButton>
#include <QWheelEvent>

#include "ui/render/offscreen.hpp"

namespace gs::ui {

GaitGlView::GaitGlView(QWidget* parent) : QOpenGLWidget(parent) {
  setFormat(gaitSurfaceFormat(4));
  setMinimumSize(200, 150);
  setFocusPolicy(Qt::StrongFocus);
  connect(&playback_, &GaitPlayback::timeChanged, this, [this](double t_s) {
    update();
    Q_EMIT timeChanged(t_s);
  });
  connect(&playback_, &GaitPlayback::settingsChanged, this, qOverload<>(&QWidget::update));
}

GaitGlView::~GaitGlView() {
  releaseGl();
  // ~QOpenGLWidget destroys the context, whose aboutToBeDestroyed would then call releaseGl
  // on what is no longer a GaitGlView (UBSan: downcast of a QOpenGLWidget).
  if (context()) disconnect(context(), nullptr, this, nullptr);
}

void GaitGlView::releaseGl() {
  if (!renderer_.isInitialized() || !context()) return;
  makeCurrent();
  renderer_.release();
  doneCurrent();
}

void GaitGlView::setScene(RobotScene scene) {
  if (!gait_.empty()) {
    try {
      scene.setGait(gait_);
    } catch (const std::invalid_argument&) {
      gait_ = GaitViewData{};  // another robot's gait: the next setGait gives this one's
    }
  }
  scene_ = std::move(scene);
  setReferenceGait(reference_);  // the ghost is of this robot, or none
  meshes_dirty_ = true;
  extent_half_steps_ = -1;
  error_.clear();
  resetCamera();
  update();
}

bool GaitGlView::setReferenceGait(const GaitViewData& reference) {
  reference_ = reference;
  ghost_scene_.reset();
  if (scene_ && !reference.empty()) {
    try {
      RobotScene ghost = *scene_;
      ghost.setGait(reference);
      ghost_scene_ = std::move(ghost);
    } catch (const std::invalid_argument&) {
      // Another robot's gait: compared in the charts and the summary, not drawn here.
    }
  }
  update();
  return ghost_scene_.has_value();
}

void GaitGlView::setGait(const GaitViewData& gait) {
  if (scene_) scene_->setGait(gait);  // throws before anything changed
  gait_ = gait;
  extent_half_steps_ = -1;
  playback_.setStepDuration(gait.empty() ? 0.0 : gait.step_duration_s);
  if (!camera_user_set_) resetCamera();
  update();
}

Eigen::Vector3d GaitGlView::followOffset_W_m() const {
  if (!follow_ || !scene_ || !scene_->hasGait()) return Eigen::Vector3d::Zero();
  const RobotPose start = scene_->poseAt(0.0, playback_.halfSteps());
  const RobotPose now = scene_->poseAt(playback_.time_s(), playback_.halfSteps());
  // Whole half steps only, so the camera moves in steps the eye can follow, not with the
  // pelvis sway: the stance sole origin of the current half step, relative to the first.
  Eigen::Vector3d d = now.X_W_stance_sole.p_AB - start.X_W_stance_sole.p_AB;
  d.z() = 0.0;
  // Between two stance soles the target glides with the playback through the half step.
  const RobotPose next = scene_->poseInStep(now.half_step + 1, 0.0);
  Eigen::Vector3d d_next = next.X_W_stance_sole.p_AB - start.X_W_stance_sole.p_AB;
  d_next.z() = 0.0;
  const double s = scene_->stepDuration_s() > 0 ? now.t_in_step_s / scene_->stepDuration_s() : 0.0;
  return d + s * (d_next - d);
}

Camera GaitGlView::effectiveCamera() const {
  Camera c = camera_;
  c.target_W_m += followOffset_W_m();
  return c;
}

FrameState GaitGlView::frameState() const {
  FrameState f;
  if (scene_) {
    f.pose = scene_->poseAt(playback_.time_s(), playback_.halfSteps());
    if (ghost_scene_) f.ghost = ghost_scene_->poseAt(playback_.time_s(), playback_.halfSteps());
    if (extent_half_steps_ != playback_.halfSteps()) {
      extent_half_steps_ = playback_.halfSteps();
      extent_W_m_ = scene_->playbackBounds(std::min(extent_half_steps_, 64));
    }
    f.ground_extent_W_m = extent_W_m_;
  }
  f.show_meshes = show_meshes_;
  f.show_stick_figure = show_stick_;
  f.show_grid = show_grid_;
  f.show_support_polygon = show_support_;
  f.sole_length_m = gait_.sole_length_m;
  f.sole_width_m = gait_.sole_width_m;
  return f;
}

void GaitGlView::setShowMeshes(bool on) {
  if (on == show_meshes_) return;
  show_meshes_ = on;
  Q_EMIT displayChanged();
  update();
}
void GaitGlView::setShowStickFigure(bool on) {
  if (on == show_stick_) return;
  show_stick_ = on;
  Q_EMIT displayChanged();
  update();
}
void GaitGlView::setShowGrid(bool on) {
  if (on == show_grid_) return;
  show_grid_ = on;
  Q_EMIT displayChanged();
  update();
}
void GaitGlView::setShowSupportPolygon(bool on) {
  if (on == show_support_) return;
  show_support_ = on;
  Q_EMIT displayChanged();
  update();
}
void GaitGlView::setFollowRobot(bool on) {
  if (on == follow_) return;
  follow_ = on;
  Q_EMIT displayChanged();
  update();
}

void GaitGlView::setCamera(const Camera& camera) {
  camera_ = camera;
  camera_user_set_ = true;
  update();
}

void GaitGlView::resetCamera() {
  if (!scene_) return;
  const double aspect = height() > 0 ? double(width()) / height() : 1.0;
  camera_.frame(scene_->playbackBounds(1), aspect);
  camera_user_set_ = false;
  update();
}

void GaitGlView::resizeGL(int, int) {
  if (!camera_user_set_) resetCamera();  // keep the robot framed until the user moves the camera
}

void GaitGlView::fail(const QString& message) {
  if (message != error_) {
    error_ = message;
    Q_EMIT renderFailed(message);
  }
}

void GaitGlView::initializeGL() {
  // A new context (first show, or the widget moved to another window): upload again.
  meshes_dirty_ = true;
  connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, &GaitGlView::releaseGl,
          Qt::UniqueConnection);
}

void GaitGlView::paintGL() {
  // Exceptions must not cross Qt's event loop: catch them here, show them, keep running.
  try {
    if (meshes_dirty_ || !renderer_.isInitialized()) {
      renderer_.initialize(scene_ ? scene_->visuals() : std::vector<LinkVisual>{});
      meshes_dirty_ = false;
    }
    const QSize size_px(int(std::lround(width() * devicePixelRatioF())),
                        int(std::lround(height() * devicePixelRatioF())));
    renderer_.render(size_px, effectiveCamera(), frameState());
  } catch (const std::exception& e) {
    fail(QString::fromStdString(e.what()));
  }
  if (!error_.isEmpty()) {
    QPainter p(this);
    p.fillRect(rect(), QColor(250, 235, 235));
    p.setPen(Qt::darkRed);
    p.drawText(rect().adjusted(12, 12, -12, -12), Qt::AlignCenter | Qt::TextWordWrap,
               tr("The 3D view cannot draw: %1").arg(error_));
  }
}

void GaitGlView::mousePressEvent(QMouseEvent* e) {
  last_mouse_ = e->position().toPoint();
  e->accept();
}

void GaitGlView::mouseMoveEvent(QMouseEvent* e) {
  const QPoint p = e->position().toPoint();
  const QPoint d = p - last_mouse_;
  last_mouse_ = p;
  if (e->buttons() & Qt::LeftButton) {
    camera_.orbit(d.x(), d.y());
  } else if (e->buttons() & (Qt::RightButton | Qt::MiddleButton)) {
    camera_.pan(d.x(), d.y(), height());
  } else {
    return;
  }
  camera_user_set_ = true;
  update();
}

void GaitGlView::mouseReleaseEvent(QMouseEvent* e) {
  e->accept();
}

void GaitGlView::mouseDoubleClickEvent(QMouseEvent* e) {
  resetCamera();
  e->accept();
}

void GaitGlView::wheelEvent(QWheelEvent* e) {
  camera_.zoom(e->angleDelta().y() / 120.0);
  camera_user_set_ = true;
  update();
  e->accept();
}

// ---------------------------------------------------------------------------------------------

GaitPlaybackBar::GaitPlaybackBar(GaitGlView* view, QWidget* parent) : QWidget(parent), view_(view) {
  auto* row = new QHBoxLayout(this);
  row->setContentsMargins(4, 2, 4, 2);
  play_ = new QToolButton(this);
  play_->setToolTip(tr("Play / pause"));
  play_->setAutoRaise(true);
  speed_ = new QComboBox(this);
  speed_->setToolTip(tr("Playback speed (× real time)"));
  for (double s : {0.1, 0.25, 0.5, 1.0, 2.0}) speed_->addItem(QStringLiteral("%1×").arg(s), s);
  loop_ = new QCheckBox(tr("Loop"), this);
  steps_ = new QSpinBox(this);
  steps_->setRange(1, 100);
  steps_->setPrefix(tr("Half steps: "));
  steps_->setToolTip(tr("Half steps played one after the other (each the mirror of the last)"));
  slider_ = new QSlider(Qt::Horizontal, this);
  slider_->setRange(0, 1000);
  slider_->setToolTip(tr("Playback time"));
  time_label_ = new QLabel(this);
  time_label_->setMinimumWidth(
      time_label_->fontMetrics().horizontalAdvance(QStringLiteral("00.000 s / 00.000 s")));
  meshes_ = new QCheckBox(tr("Meshes"), this);
  stick_ = new QCheckBox(tr("Stick figure"), this);
  for (QWidget* w : std::initializer_list<QWidget*>{play_, speed_, loop_, steps_})
    row->addWidget(w);
  row->addWidget(slider_, 1);
  for (QWidget* w : std::initializer_list<QWidget*>{time_label_, meshes_, stick_})
    row->addWidget(w);

  GaitPlayback* pb = view_->playback();
  connect(play_, &QToolButton::clicked, pb, &GaitPlayback::togglePlaying);
  connect(speed_, &QComboBox::currentIndexChanged, this,
          [this, pb](int i) { pb->setSpeed(speed_->itemData(i).toDouble()); });
  connect(loop_, &QCheckBox::toggled, pb, &GaitPlayback::setLoop);
  connect(steps_, &QSpinBox::valueChanged, pb, &GaitPlayback::setHalfSteps);
  connect(slider_, &QSlider::valueChanged, this,
          [pb](int v) { pb->setTime(pb->duration_s() * v / 1000.0); });
  connect(meshes_, &QCheckBox::toggled, view_, &GaitGlView::setShowMeshes);
  connect(stick_, &QCheckBox::toggled, view_, &GaitGlView::setShowStickFigure);

  connect(pb, &GaitPlayback::timeChanged, this, &GaitPlaybackBar::syncTime);
  connect(pb, &GaitPlayback::playingChanged, this, &GaitPlaybackBar::syncFromPlayback);
  connect(pb, &GaitPlayback::settingsChanged, this, &GaitPlaybackBar::syncFromPlayback);
  connect(view_, &GaitGlView::displayChanged, this, &GaitPlaybackBar::syncFromPlayback);
  syncFromPlayback();
}

void GaitPlaybackBar::syncFromPlayback() {
  const GaitPlayback* pb = view_->playback();
  const QSignalBlocker b1(speed_), b2(loop_), b3(steps_), b4(meshes_), b5(stick_);
  play_->setIcon(
      style()->standardIcon(pb->isPlaying() ? QStyle::SP_MediaPause : QStyle::SP_MediaPlay));
  play_->setEnabled(pb->duration_s() > 0.0);
  int best = 0;
  for (int i = 0; i < speed_->count(); ++i) {
    if (std::abs(speed_->itemData(i).toDouble() - pb->speed()) <
        std::abs(speed_->itemData(best).toDouble() - pb->speed())) {
      best = i;
    }
  }
  speed_->setCurrentIndex(best);
  loop_->setChecked(pb->loop());
  steps_->setValue(pb->halfSteps());
  meshes_->setChecked(view_->showMeshes());
  stick_->setChecked(view_->showStickFigure());
  syncTime(pb->time_s());
}

void GaitPlaybackBar::syncTime(double t_s) {
  const GaitPlayback* pb = view_->playback();
  const double T = pb->duration_s();
  const QSignalBlocker b(slider_);
  slider_->setEnabled(T > 0.0);
  slider_->setValue(T > 0.0 ? int(std::lround(1000.0 * t_s / T)) : 0);
  time_label_->setText(QStringLiteral("%1 s / %2 s").arg(t_s, 0, 'f', 3).arg(T, 0, 'f', 3));
}

}  // namespace gs::ui
