#include "ui/render/gait_playback.hpp"

#include <algorithm>
#include <cmath>

namespace gs::ui {

GaitPlayback::GaitPlayback(QObject* parent) : QObject(parent) {
  timer_.setInterval(16);  // ~60 Hz; the step is the measured wall time, not the interval
  timer_.setTimerType(Qt::PreciseTimer);
  connect(&timer_, &QTimer::timeout, this, &GaitPlayback::tick);
}

void GaitPlayback::setStepDuration(double step_duration_s) {
  step_duration_s_ =
      (std::isfinite(step_duration_s) && step_duration_s > 0.0) ? step_duration_s : 0.0;
  if (step_duration_s_ == 0.0) pause();
  Q_EMIT settingsChanged();
  setTime(t_s_);
}

void GaitPlayback::play() {
  if (duration_s() <= 0.0 || timer_.isActive()) return;
  if (t_s_ >= duration_s() && !loop_) setTime(0.0);
  clock_.start();
  timer_.start();
  Q_EMIT playingChanged(true);
}

void GaitPlayback::pause() {
  if (!timer_.isActive()) return;
  timer_.stop();
  Q_EMIT playingChanged(false);
}

void GaitPlayback::setPlaying(bool playing) {
  playing ? play() : pause();
}
void GaitPlayback::togglePlaying() {
  setPlaying(!isPlaying());
}

void GaitPlayback::setTime(double t_s) {
  const double t = std::clamp(std::isfinite(t_s) ? t_s : 0.0, 0.0, duration_s());
  if (t == t_s_) return;
  t_s_ = t;
  Q_EMIT timeChanged(t_s_);
}

void GaitPlayback::setSpeed(double factor) {
  const double s = std::clamp(std::isfinite(factor) ? factor : 1.0, 0.01, 100.0);
  if (s == speed_) return;
  speed_ = s;
  Q_EMIT settingsChanged();
}

void GaitPlayback::setLoop(bool loop) {
  if (loop == loop_) return;
  loop_ = loop;
  Q_EMIT settingsChanged();
}

void GaitPlayback::setHalfSteps(int half_steps) {
  const int n = std::clamp(half_steps, 1, 1000);
  if (n == half_steps_) return;
  half_steps_ = n;
  Q_EMIT settingsChanged();
  setTime(t_s_);
}

void GaitPlayback::advance(double wall_dt_s) {
  const double T = duration_s();
  if (T <= 0.0) return;
  double t = t_s_ + speed_ * std::max(0.0, wall_dt_s);
  if (t >= T) {
    if (loop_) {
      t = std::fmod(t, T);
    } else {
      t = T;
      pause();
    }
  }
  setTime(t);
}

void GaitPlayback::tick() {
  const double dt_s = clock_.nsecsElapsed() * 1e-9;
  clock_.restart();
  advance(std::min(dt_s, 0.25));  // a stalled event loop does not jump the robot ahead
}

}  // namespace gs::ui
