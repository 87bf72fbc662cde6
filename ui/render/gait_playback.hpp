#pragma once
// The playback clock of the 3D view, shared with the charts: a time t in [0, N · T_s] over N
// half steps that advances with the wall clock times a speed factor while playing, stops or
// wraps at the end. No GL; the view, the control bar and the charts all connect to it.

#include <QElapsedTimer>
#include <QObject>
#include <QTimer>

namespace gs::ui {

class GaitPlayback : public QObject {
  Q_OBJECT
 public:
  explicit GaitPlayback(QObject* parent = nullptr);

  double time_s() const { return t_s_; }
  double stepDuration_s() const { return step_duration_s_; }
  int halfSteps() const { return half_steps_; }
  double duration_s() const { return half_steps_ * step_duration_s_; }  ///< N · T_s
  double speed() const { return speed_; }
  bool loop() const { return loop_; }
  bool isPlaying() const { return timer_.isActive(); }

  /// T_s (s) of the gait; ≤ 0 or NaN: no gait (playback stays at 0). Keeps t if still inside.
  void setStepDuration(double step_duration_s);

 public Q_SLOTS:
  void play();  ///< from the start if at the end and not looping
  void pause();
  void setPlaying(bool playing);
  void togglePlaying();
  /// Clamped into [0, duration]; emits timeChanged if it changed.
  void setTime(double t_s);
  /// Slow motion < 1 < fast forward; clamped into [0.01, 100].
  void setSpeed(double factor);
  void setLoop(bool loop);
  /// N ≥ 1 half steps (clamped into [1, 1000]); t clamped into the new duration.
  void setHalfSteps(int half_steps);
  /// Advances by dt of wall-clock time (s) as a tick does; public for tests.
  void advance(double wall_dt_s);

 Q_SIGNALS:
  void timeChanged(double t_s);
  void playingChanged(bool playing);
  /// Duration, step count, speed or loop changed.
  void settingsChanged();

 private:
  void tick();

  double t_s_ = 0.0;
  double step_duration_s_ = 0.0;
  int half_steps_ = 2;
  double speed_ = 1.0;
  bool loop_ = true;
  QTimer timer_;
  QElapsedTimer clock_;
};

}  // namespace gs::ui
