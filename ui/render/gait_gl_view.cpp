#include "ui/render/gait_gl_view.hpp"

#include <algorithm>
#include <cmath>
#include <exception>

#include <QBuffer>
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QMessageBox>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QPainter>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>
#include <QStyle>
#include <QToolButton>
#include <QToolTip>
#include <QVBoxLayout>
#include <QWheelEvent>

#include "io/atomic_file.hpp"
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
  trail_half_steps_ = -1;
  recorded_trail_.clear();
  recorded_footprints_.clear();
  recorded_trail_built_ = false;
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

void GaitGlView::setRecordedWalk(RecordedWalk walk) {
  walk.check();
  recorded_ = std::move(walk);
  recorded_trail_.clear();
  recorded_footprints_.clear();
  recorded_trail_built_ = false;
  update();
}

void GaitGlView::recordedFrame(FrameState& f) const {
  const RecordedWalk& r = recorded_;
  const double t = playback_.time_s();
  const std::size_t k = r.sampleAt(t);
  auto poseOf = [&](std::size_t i, bool ghost) {
    return scene_->poseFromTrunk(ghost ? r.X_W_trunk_ghost[i] : r.X_W_trunk[i],
                                 ghost ? r.q_ghost_rad[i] : r.q_rad[i], r.stance[i] == 0,
                                 r.half_step[i], t - r.half_step[i] * scene_->stepDuration_s());
  };
  f.pose = poseOf(k, false);
  // Past the recording's end (a fall ends it early) the robot lies as it ended, and the plan
  // walks on: the app's own playback of the gait, which the ghost follows to the sampling's
  // interpolation error while the recording lasts.
  if (r.hasGhost() && (t <= r.t_s.back() || !scene_->hasGait()))
    f.ghost = poseOf(k, true);
  else if (r.hasGhost())
    f.ghost = scene_->poseAt(t, playback_.halfSteps());
  if (show_forces_ && k < r.cop_stance_m.size() && std::isfinite(r.cop_stance_m[k].x()) &&
      gait_.weight_N > 0) {
    const Pose& X_W_S = f.pose.X_W_stance_sole;
    f.p_W_cop_m = X_W_S * Eigen::Vector3d(r.cop_stance_m[k].x(), r.cop_stance_m[k].y(), 0.0);
    f.F_W_N = X_W_S.R_AB * r.force_stance_N[k];
    f.arrow_m_per_N = 0.5 * std::max(0.05, extent_W_m_.sizes().z()) / gait_.weight_N;
  }
  if (!show_trail_) return;
  if (!recorded_trail_built_) {
    recorded_trail_built_ = true;
    const double dt = scene_->stepDuration_s() > 0 ? scene_->stepDuration_s() / 24.0 : 0.02;
    double next_t = -1.0;
    int last_step = -1;
    for (std::size_t i = 0; i < r.t_s.size(); ++i) {
      const bool new_step = r.half_step[i] != last_step;
      if (r.t_s[i] < next_t && !new_step) continue;
      const RobotPose p = poseOf(i, false);
      if (r.t_s[i] >= next_t) {
        recorded_trail_.emplace_back(r.t_s[i], p.p_W_com_m);
        next_t = r.t_s[i] + dt;
      }
      if (new_step) recorded_footprints_.emplace_back(r.half_step[i], p.X_W_stance_sole);
      last_step = r.half_step[i];
    }
  }
  // The soles the robot stood on in the half steps before this one, where they were at each
  // half step's start.
  for (const auto& [m, X] : recorded_footprints_) {
    if (m >= r.half_step[k]) break;
    f.footprints_W.push_back(X);
  }
  for (const auto& [t0, p] : recorded_trail_) {
    if (t0 > t) break;
    f.com_trail_W_m.push_back(p);
  }
  f.com_trail_W_m.push_back(f.pose.p_W_com_m);
}

void GaitGlView::setGait(const GaitViewData& gait) {
  if (scene_) scene_->setGait(gait);  // throws before anything changed
  gait_ = gait;
  extent_half_steps_ = -1;
  trail_half_steps_ = -1;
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
  if (scene_ && !recorded_.empty()) {
    f.ghost.reset();  // a recorded walk's ghost is its own (the plan), not a reference run
    recordedFrame(f);
  } else if (scene_ && scene_->hasGait() && !gait_.empty()) {
    const RobotPose& pose = f.pose;
    // The ground wrench of this instant: the half step's sample, mirrored on odd steps (the
    // mirror image's wrench in the other sole's frame: y components negated).
    const std::size_t k = gait_.sampleAt(pose.t_in_step_s);
    const double mirror = pose.stance_is_first_sole ? 1.0 : -1.0;
    if (show_forces_ && k < gait_.cop_S_m.size() && k < gait_.force_S_N.size() &&
        std::isfinite(gait_.cop_S_m[k].x()) && gait_.weight_N > 0) {
      const Eigen::Vector3d cop_S(gait_.cop_S_m[k].x(), mirror * gait_.cop_S_m[k].y(), 0.0);
      const Eigen::Vector3d F_S(gait_.force_S_N[k].x(), mirror * gait_.force_S_N[k].y(),
                                gait_.force_S_N[k].z());
      f.p_W_cop_m = pose.X_W_stance_sole * cop_S;
      f.F_W_N = pose.X_W_stance_sole.R_AB * F_S;
      // The weight m g is drawn as long as half the robot's standing height.
      f.arrow_m_per_N = 0.5 * std::max(0.05, extent_W_m_.sizes().z()) / gait_.weight_N;
    }
    if (show_trail_) {
      for (int m = 0; m < pose.half_step; ++m) f.footprints_W.push_back(scene_->X_W_stanceSole(m));
      if (trail_half_steps_ != playback_.halfSteps()) {
        trail_half_steps_ = playback_.halfSteps();
        trail_.clear();
        const int n = trail_half_steps_;
        for (int m = 0; m < n; ++m) {
          for (int j = 0; j < 24; ++j) {
            const double t = scene_->stepDuration_s() * j / 24.0;
            trail_.emplace_back(m * scene_->stepDuration_s() + t,
                                scene_->poseInStep(m, t).p_W_com_m);
          }
        }
      }
      for (const auto& [t, p] : trail_) {
        if (t > playback_.time_s()) break;
        f.com_trail_W_m.push_back(p);
      }
      f.com_trail_W_m.push_back(pose.p_W_com_m);
    }
  }
  f.show_meshes = show_meshes_;
  f.show_stick_figure = show_stick_;
  f.show_grid = show_grid_;
  f.show_support_polygon = show_support_;
  f.sole_length_m = gait_.sole_length_m;
  f.sole_width_m = gait_.sole_width_m;
  return f;
}

void GaitGlView::setDisplayFlag(bool& flag, bool on) {
  if (on == flag) return;
  flag = on;
  Q_EMIT displayChanged();
  update();
}

void GaitGlView::setShowMeshes(bool on) {
  setDisplayFlag(show_meshes_, on);
}
void GaitGlView::setShowStickFigure(bool on) {
  setDisplayFlag(show_stick_, on);
}
void GaitGlView::setShowGrid(bool on) {
  setDisplayFlag(show_grid_, on);
}
void GaitGlView::setShowSupportPolygon(bool on) {
  setDisplayFlag(show_support_, on);
}
void GaitGlView::setFollowRobot(bool on) {
  setDisplayFlag(follow_, on);
}

void GaitGlView::setShowForces(bool on) {
  setDisplayFlag(show_forces_, on);
}
void GaitGlView::setShowTrail(bool on) {
  setDisplayFlag(show_trail_, on);
}

void GaitGlView::stepFrames(int samples) {
  playback_.pause();
  const int n = gait_.empty() ? 50 : std::max(2, static_cast<int>(gait_.t_s.size()));
  const double T = playback_.stepDuration_s() > 0 ? playback_.stepDuration_s() : 1.0;
  const double dt = T / (n - 1);
  // To the sampling grid first, then `samples` on: repeated presses land on the samples.
  const double k = std::round(playback_.time_s() / dt);
  playback_.setTime((k + samples) * dt);
}

void GaitGlView::keyPressEvent(QKeyEvent* e) {
  switch (e->key()) {
    case Qt::Key_Space: playback_.setPlaying(!playback_.isPlaying()); break;
    case Qt::Key_Right: stepFrames(1); break;
    case Qt::Key_Left: stepFrames(-1); break;
    case Qt::Key_Home:
      playback_.pause();
      playback_.setTime(0.0);
      break;
    case Qt::Key_End:
      playback_.pause();
      playback_.setTime(playback_.duration_s());
      break;
    default: QOpenGLWidget::keyPressEvent(e); return;
  }
  e->accept();
}

QStringList GaitGlView::exportFrames(const QString& dir, double fps) {
  if (!scene_ || gait_.empty()) throw std::runtime_error("there is no gait to play");
  if (!(fps > 0.0) || fps > 240.0)
    throw std::invalid_argument("frames per second must be in (0, 240]");
  const double duration = playback_.duration_s();
  const int frames = static_cast<int>(std::floor(duration * fps + 1e-9)) + 1;
  if (frames > 2000)
    throw std::invalid_argument(std::to_string(frames) +
                                " frames (more than 2000): lower the rate or the half steps");
  if (!QDir(dir).exists()) throw std::runtime_error(dir.toStdString() + ": no such folder");
  const int digits = std::max(4, static_cast<int>(QString::number(frames).size()));
  // The playback as it was, whatever happens; no time signal per frame (the charts' cursors
  // would follow every frame).
  struct Restore {
    GaitGlView* view;
    double time_s;
    bool playing, legend;
    ~Restore() {
      view->show_legend_ = legend;
      view->playback_.setTime(time_s);
      view->playback_.setPlaying(playing);
    }
  } restore{this, playback_.time_s(), playback_.isPlaying(), show_legend_};
  playback_.pause();
  show_legend_ = false;
  std::vector<std::pair<std::string, std::string>> files;
  QStringList paths;
  {
    const QSignalBlocker quiet(&playback_);
    for (int i = 0; i < frames; ++i) {
      playback_.setTime(i / fps);
      const QImage image = grabFramebuffer();
      if (image.isNull()) throw std::runtime_error("the 3D view gave no image to save");
      QByteArray bytes;
      QBuffer buffer(&bytes);
      buffer.open(QIODevice::WriteOnly);
      if (!image.save(&buffer, "PNG")) throw std::runtime_error("a frame cannot be encoded as PNG");
      const QString p =
          QDir(dir).filePath(QStringLiteral("frame-%1.png").arg(i + 1, digits, 10, QChar('0')));
      files.emplace_back(p.toStdString(), bytes.toStdString());
      paths << p;
    }
  }
  writeFilesAtomically(files);  // all or nothing; throws naming the path
  return paths;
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
  if (error_.isEmpty() && show_legend_) drawLegend();
  if (!error_.isEmpty()) {
    QPainter p(this);
    p.fillRect(rect(), QColor(250, 235, 235));
    p.setPen(Qt::darkRed);
    p.drawText(rect().adjusted(12, 12, -12, -12), Qt::AlignCenter | Qt::TextWordWrap,
               tr("The 3D view cannot draw: %1").arg(error_));
  }
}

void GaitGlView::drawLegend() {
  // What the lines are, in the corner, as a simulator's viewer says it.
  QStringList lines;
  if (show_support_) lines << tr("green: stance sole (support polygon)");
  if (show_forces_)
    lines << (recorded_.empty()
                  ? tr("orange arrow: ground force at the CoP (m g = half the height)")
                  : tr("orange arrow: MuJoCo's contact force at its CoP (m g = half the height)"));
  if (show_trail_) lines << tr("black: CoM path and its ground shadow; grey: past footprints");
  if (!recorded_.empty()) {
    lines << tr("solid: the simulated walk (MuJoCo)");
    if (recorded_.hasGhost()) lines << tr("translucent blue: the planned gait");
  } else if (ghost_scene_) {
    lines << tr("translucent blue: the reference run");
  }
  lines << tr("Space play/pause · ←/→ one sample · Home/End · drag: orbit, right-drag: pan");
  QPainter p(this);
  QFont font = p.font();
  font.setPointSizeF(std::max(7.0, font.pointSizeF() - 1.0));
  p.setFont(font);
  const QFontMetrics fm(font);
  int w = 0;
  for (const QString& l : lines) w = std::max(w, fm.horizontalAdvance(l));
  const QRect box(8, 8, w + 12, static_cast<int>(lines.size()) * fm.height() + 8);
  p.fillRect(box, QColor(255, 255, 255, 190));
  p.setPen(QColor(40, 40, 40));
  for (qsizetype i = 0; i < lines.size(); ++i)
    p.drawText(box.left() + 6, box.top() + 4 + fm.ascent() + static_cast<int>(i) * fm.height(),
               lines[i]);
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

GaitPlaybackBar::GaitPlaybackBar(GaitGlView* view, QWidget* parent, bool two_rows)
    : QWidget(parent), view_(view) {
  auto* rows = new QVBoxLayout(this);
  rows->setContentsMargins(4, 2, 4, 2);
  rows->setSpacing(2);
  auto* row = new QHBoxLayout;
  row->setContentsMargins(0, 0, 0, 0);
  rows->addLayout(row);
  // Two rows (a narrow view): the clock on the first, the display toggles on the second.
  QHBoxLayout* toggles = row;
  if (two_rows) {
    toggles = new QHBoxLayout;
    toggles->setContentsMargins(0, 0, 0, 0);
    rows->addLayout(toggles);
  }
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
  slider_->setMinimumWidth(60);  // a narrow bar squeezes the toggles, not the slider
  time_label_ = new QLabel(this);
  time_label_->setMinimumWidth(
      time_label_->fontMetrics().horizontalAdvance(QStringLiteral("00.000 s / 00.000 s")));
  meshes_ = new QCheckBox(tr("Meshes"), this);
  stick_ = new QCheckBox(tr("Stick figure"), this);
  forces_ = new QCheckBox(tr("Force"), this);
  forces_->setToolTip(tr("The ground force on the stance foot, an arrow from the CoP"));
  trail_ = new QCheckBox(tr("Trail"), this);
  trail_->setToolTip(tr("The CoM's path so far with its ground shadow, and past footprints"));
  frames_ = new QToolButton(this);
  frames_->setText(tr("Frames…"));
  frames_->setToolTip(tr("Save the whole playback as PNG frames (30 per second) into a folder"));
  for (QWidget* w : std::initializer_list<QWidget*>{play_, speed_, loop_, steps_})
    row->addWidget(w);
  row->addWidget(slider_, 1);
  row->addWidget(time_label_);
  for (QWidget* w : std::initializer_list<QWidget*>{meshes_, stick_, forces_, trail_, frames_})
    toggles->addWidget(w);
  if (two_rows) toggles->addStretch(1);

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
  connect(forces_, &QCheckBox::toggled, view_, &GaitGlView::setShowForces);
  connect(trail_, &QCheckBox::toggled, view_, &GaitGlView::setShowTrail);
  connect(frames_, &QToolButton::clicked, this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(this, tr("Save the frames into"));
    if (dir.isEmpty()) return;
    try {
      const QStringList files = view_->exportFrames(dir, 30.0);
      QToolTip::showText(frames_->mapToGlobal(QPoint(0, 0)),
                         tr("Wrote %1 frames into %2").arg(files.size()).arg(dir), frames_);
    } catch (const std::exception& e) {  // nothing written (all or nothing)
      QMessageBox::warning(this, tr("Cannot save the frames"), QString::fromStdString(e.what()));
    }
  });

  connect(pb, &GaitPlayback::timeChanged, this, &GaitPlaybackBar::syncTime);
  connect(pb, &GaitPlayback::playingChanged, this, &GaitPlaybackBar::syncFromPlayback);
  connect(pb, &GaitPlayback::settingsChanged, this, &GaitPlaybackBar::syncFromPlayback);
  connect(view_, &GaitGlView::displayChanged, this, &GaitPlaybackBar::syncFromPlayback);
  syncFromPlayback();
}

void GaitPlaybackBar::syncFromPlayback() {
  const GaitPlayback* pb = view_->playback();
  const QSignalBlocker b1(speed_), b2(loop_), b3(steps_), b4(meshes_), b5(stick_), b6(forces_),
      b7(trail_);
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
  forces_->setChecked(view_->showForces());
  trail_->setChecked(view_->showTrail());
  frames_->setEnabled(pb->duration_s() > 0.0);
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
