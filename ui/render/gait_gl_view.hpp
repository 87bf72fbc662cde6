#pragma once
// The 3D view widget: a QOpenGLWidget drawing the GaitRenderer, an orbit camera driven by the
// mouse (left drag: orbit; right or middle drag: pan; wheel: zoom; double click: frame the
// robot again) and a GaitPlayback clock over N half steps.
//
// Typical use by the main window:
//   view->setScene(gs::ui::RobotScene::load(prepared.model()));   // throws naming a bad mesh
//   view->setGait(viewData);                                        // T_s, sole size, framing
//   connect(view, &GaitGlView::timeChanged, charts, &Charts::setCursorTime);
//   connect(charts, &Charts::timeClicked, view, &GaitGlView::setTime);  // t in [0, N T_s]
//   layout->addWidget(new GaitPlaybackBar(view));

#include <optional>

#include <QOpenGLWidget>
#include <QPoint>

#include "ui/render/camera.hpp"
#include "ui/render/gait_playback.hpp"
#include "ui/render/gait_renderer.hpp"
#include "ui/render/robot_scene.hpp"

class QCheckBox;
class QComboBox;
class QLabel;
class QSlider;
class QSpinBox;
class QToolButton;

namespace gs::ui {

class GaitGlView : public QOpenGLWidget {
  Q_OBJECT
 public:
  explicit GaitGlView(QWidget* parent = nullptr);
  ~GaitGlView() override;

  /// The robot to draw (meshes uploaded at the next paint); the current gait is re-applied
  /// to it. Throws std::invalid_argument (from RobotScene::setGait) if the gait does not fit.
  void setScene(RobotScene scene);
  /// The gait to play back (empty: the zero posture). Sets T_s on the playback, the support
  /// polygon from the sole size, and frames the camera on the first gait shown. Throws
  /// std::invalid_argument if it does not fit the scene's model.
  void setGait(const GaitViewData& gait);
  const std::optional<RobotScene>& scene() const { return scene_; }
  /// A pinned reference run drawn as a ghost at the same playback time (its own T_s), if it
  /// is a gait of this scene's robot (same joints); false, and no ghost, otherwise. Empty
  /// view data clears it.
  bool setReferenceGait(const GaitViewData& reference);
  bool hasGhost() const { return ghost_scene_.has_value() || recorded_.hasGhost(); }
  /// A recorded walk (a simulation) played instead of the gait: the robot posed from its
  /// samples at the playback time (the last sample at or before it; after a fall, as it lay
  /// when the recording ended), its ghost (the plan; past the recording's end, the gait's own
  /// playback) in place of a reference run's, the
  /// force arrow from its contact force at its CoP. The gait (setGait) still gives T_s, the
  /// sole size and the camera's framing and following. Empty: back to the gait's motion.
  /// Throws std::invalid_argument (RecordedWalk::check) before anything changed.
  void setRecordedWalk(RecordedWalk walk);
  const RecordedWalk& recordedWalk() const { return recorded_; }

  GaitPlayback* playback() { return &playback_; }
  double time_s() const { return playback_.time_s(); }
  const Camera& camera() const { return camera_; }
  /// The camera as drawn: with followRobot() its target moves with the pelvis over the ground.
  Camera effectiveCamera() const;
  /// What the next paint draws (the pose at time_s()).
  FrameState frameState() const;

  bool showMeshes() const { return show_meshes_; }
  bool showStickFigure() const { return show_stick_; }
  bool showGrid() const { return show_grid_; }
  bool showSupportPolygon() const { return show_support_; }
  bool followRobot() const { return follow_; }
  bool showForces() const { return show_forces_; }
  bool showTrail() const { return show_trail_; }
  bool showLegend() const { return show_legend_; }
  /// The legend in the corner (what each line is, the keys); off in exported frames.
  void setShowLegend(bool on) {
    show_legend_ = on;
    update();
  }
  /// Renders the whole playback (N half steps) at `fps` frames per second as PNG files
  /// frame-0001.png … (at least 4 digits, as many as the count needs) into the existing folder
  /// `dir`, all or nothing, at the view's size and camera, without the legend; at most 2000
  /// frames. Returns the files written; throws naming what failed (no scene or gait, no such
  /// folder, an image that cannot be encoded, a write), the playback left as it was.
  QStringList exportFrames(const QString& dir, double fps);
  /// The last GL or scene error ("" when fine); also drawn into the view.
  const QString& renderError() const { return error_; }
  /// "OpenGL 4.5 (Core Profile) Mesa 22.3.6, llvmpipe …" once initialised.
  QString glDescription() const { return renderer_.glDescription(); }

 public Q_SLOTS:
  void play() { playback_.play(); }
  void pause() { playback_.pause(); }
  void setPlaying(bool playing) { playback_.setPlaying(playing); }
  void setSpeed(double factor) { playback_.setSpeed(factor); }
  void setLoop(bool loop) { playback_.setLoop(loop); }
  void setHalfSteps(int half_steps) { playback_.setHalfSteps(half_steps); }
  /// t in [0, N T_s] (s), clamped.
  void setTime(double t_s) { playback_.setTime(t_s); }
  void setShowMeshes(bool on);
  void setShowStickFigure(bool on);
  void setShowGrid(bool on);
  void setShowSupportPolygon(bool on);
  void setFollowRobot(bool on);
  /// The ground force arrow at the CoP.
  void setShowForces(bool on);
  /// The CoM's path so far, with its ground projection, and the past steps' footprints.
  void setShowTrail(bool on);
  /// Moves the time by `samples` of the half step's sampling (T_s / (samples − 1)); pauses.
  void stepFrames(int samples);
  void setCamera(const Camera& camera);
  /// Frames the first half step's motion from the current viewing direction; the view keeps
  /// it framed on resizes until the mouse or setCamera moves the camera.
  void resetCamera();

 Q_SIGNALS:
  /// The playback time moved (s, in [0, N T_s]), by playing, by setTime or by the bar.
  void timeChanged(double t_s);
  void displayChanged();  ///< a show… toggle or follow changed
  void renderFailed(const QString& message);

 protected:
  void initializeGL() override;
  void resizeGL(int w, int h) override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void mouseDoubleClickEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  /// Space: play / pause; ← / →: one sample back / on (paused); Home / End: start / end.
  void keyPressEvent(QKeyEvent* e) override;

 private:
  void releaseGl();
  void fail(const QString& message);
  /// Sets one of the show… / follow flags; a change emits displayChanged and repaints.
  void setDisplayFlag(bool& flag, bool on);
  Eigen::Vector3d followOffset_W_m() const;

  std::optional<RobotScene> scene_;
  std::optional<RobotScene> ghost_scene_;  ///< scene_'s robot playing the reference gait
  RecordedWalk recorded_;
  /// Of recorded_: the CoM every ~T_s / 24 (t, p_W_com_m) and each half step's first stance
  /// sole (m, X_W_S), built on the first frame that needs them.
  mutable std::vector<std::pair<double, Eigen::Vector3d>> recorded_trail_;
  mutable std::vector<std::pair<int, Pose>> recorded_footprints_;
  mutable bool recorded_trail_built_ = false;
  void recordedFrame(FrameState& f) const;
  GaitViewData reference_;
  GaitViewData gait_;
  GaitPlayback playback_;
  GaitRenderer renderer_;
  Camera camera_;
  bool camera_user_set_ = false;  ///< moved by the mouse or setCamera: no automatic framing
  bool meshes_dirty_ = true;
  bool show_meshes_ = true, show_stick_ = false, show_grid_ = true, show_support_ = true,
       follow_ = true, show_forces_ = true, show_trail_ = true, show_legend_ = true;
  /// The CoM over the whole playback every T_s / 24, (t, p_W_com) (cache; key: half steps).
  mutable std::vector<std::pair<double, Eigen::Vector3d>> trail_;
  mutable int trail_half_steps_ = -1;
  void drawLegend();
  QPoint last_mouse_;
  QString error_;
  mutable int extent_half_steps_ = -1;  ///< playbackBounds cache key (-1: stale)
  mutable Eigen::AlignedBox3d extent_W_m_;
};

/// The playback controls of a GaitGlView: play/pause, speed, loop, half steps, a time slider
/// with the time, and the mesh / stick figure toggles. Follows the view's playback both ways.
class GaitPlaybackBar : public QWidget {
  Q_OBJECT
 public:
  /// `two_rows`: the display toggles on a second row, for a narrow view.
  explicit GaitPlaybackBar(GaitGlView* view, QWidget* parent = nullptr, bool two_rows = false);

  QToolButton* playButton() const { return play_; }
  QSlider* timeSlider() const { return slider_; }

 private:
  void syncFromPlayback();
  void syncTime(double t_s);

  GaitGlView* view_;
  QToolButton* play_;
  QComboBox* speed_;
  QCheckBox* loop_;
  QSpinBox* steps_;
  QSlider* slider_;
  QLabel* time_label_;
  QCheckBox* meshes_;
  QCheckBox* stick_;
  QCheckBox* forces_;
  QCheckBox* trail_;
  QToolButton* frames_;
};

}  // namespace gs::ui
