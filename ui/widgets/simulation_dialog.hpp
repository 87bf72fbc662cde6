#pragma once
// Run ▸ Simulate in MuJoCo… (issue #17, part 3): the result the main window shows, walked in
// MuJoCo (sim/simulation.hpp) on the worker thread with progress and cancel. The options (half
// steps, friction and trunk mass scales, actuator delay, armature, a scale on the default
// gains); then the verdict (walked N of N, or fell at t because …) and the figures, a table
// of per-joint tracking, and plots over the run's time: the tracking error per joint, the
// stance foot's CoP in its sole (x, y) and the normal force, MuJoCo's against the plan's. The
// simulated walk plays in the dialog's 3D view with the plan as a translucent ghost; the
// charts' time cursor is the playback's (a click in a chart moves both). Export writes
// sim.json and sim.csv as `gaitstudio-cli simulate` does, and the plots as PNG and SVG.
//
// A simulation belongs to one result: when the main window shows another, the dialog says the
// simulation shown is of the previous result (Run simulates the shown one); when another study
// is opened, it is cleared.

#include <QDialog>

#include <memory>

#include "ui/core/gait_view_data.hpp"
#include "ui/widgets/engine_runner.hpp"

class QDoubleSpinBox;
class QLabel;
class QPlainTextEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTableWidget;
class QTabWidget;

namespace gs::ui {

class GaitGlView;
class SimTrackingChart;
class SimCopChart;
class SimForceChart;
class TimeChartView;

class SimulationDialog : public QDialog {
  Q_OBJECT
 public:
  SimulationDialog(EngineRunner* runner, QWidget* parent = nullptr);

  /// The result to simulate: the main window's shown one (`stale`: it answers another study
  /// than the editor's). A simulation shown of another result is then marked as the previous
  /// result's. An outcome without a gait leaves Run off, saying why.
  void setSubject(const SolveOutcome& subject, bool stale = false);
  /// Forgets the simulation and the subject (another study was opened).
  void clearResults();

  void setSteps(int half_steps);
  void setFrictionScale(double scale);
  void setTrunkMassScale(double scale);
  void setActuatorDelay_ms(double ms);
  void setArmature_kgm2(double armature);
  void setGainScale(double scale);
  /// The options as the fields give them (gains empty: the defaults, scaled in the worker).
  SimulationOptions options() const;

  /// Starts the simulation of the subject (false, the status line says why: no subject, no
  /// gait, another run, a build without MuJoCo).
  bool start();
  void cancel();
  bool isRunning() const { return mine_; }
  /// Writes sim.json, sim.csv and the plots (sim-tracking-error, sim-cop-x, sim-cop-y,
  /// sim-normal-force; .png and .svg) into `dir`, all or nothing (the folder is created if
  /// missing); the files written, empty (the status line says why) on failure.
  QStringList exportTo(const QString& dir);
  static QStringList plotNames();

  /// The simulation shown (null before the first, or after clearResults).
  const SimOutcome* outcome() const { return shown_.sim ? &shown_ : nullptr; }
  /// Whether the simulation shown is of another result than the subject.
  bool showsPreviousResult() const;
  /// The playback time (s, 0 … N T_s): the charts' cursor and the 3D view's.
  void setTime(double t_s);
  double time_s() const { return time_s_; }

  QLabel* verdictLabel() const { return verdict_; }
  QLabel* figuresLabel() const { return figures_; }
  QLabel* statusLabel() const { return status_; }
  QLabel* previousLabel() const { return previous_; }
  QProgressBar* progressBar() const { return bar_; }
  QTableWidget* jointTable() const { return table_; }
  QPushButton* runButton() const { return run_; }
  QPushButton* cancelButton() const { return cancel_; }
  QPushButton* exportButton() const { return export_; }
  SimTrackingChart* trackingChart() const { return tracking_; }
  SimCopChart* copChart(int axis) const { return cop_[axis]; }
  SimForceChart* forceChart() const { return force_; }
  /// The dialog's 3D view; null where the platform has no OpenGL.
  GaitGlView* glView() const { return gl_; }
  /// Progress ticks received from the simulation in flight (or the last one).
  int ticksReceived() const { return ticks_; }

 Q_SIGNALS:
  void simulationFinished();

 private:
  void onTick(const SimTick& tick);
  void onFinished(const SimOutcome& outcome);
  void showSimulation(const SimOutcome& outcome);
  void clearShown();
  void updateButtons();
  void updateSubjectLabel();

  EngineRunner* runner_;
  SolveOutcome subject_;
  bool subject_stale_ = false;
  SimOutcome shown_;
  GaitViewData shown_view_;  ///< the simulated result's view (T_s, soles, weight)
  GaitViewData running_view_;
  bool mine_ = false;
  int ticks_ = 0;
  double time_s_ = 0.0;
  std::string scene_key_;  ///< the URDF and locks the 3D view's scene is of

  QLabel* subject_label_ = nullptr;
  QLabel* previous_ = nullptr;
  QSpinBox* steps_ = nullptr;
  QDoubleSpinBox* friction_ = nullptr;
  QDoubleSpinBox* trunk_mass_ = nullptr;
  QDoubleSpinBox* delay_ = nullptr;
  QDoubleSpinBox* armature_ = nullptr;
  QDoubleSpinBox* gains_ = nullptr;
  QPushButton* run_ = nullptr;
  QPushButton* cancel_ = nullptr;
  QPushButton* export_ = nullptr;
  QProgressBar* bar_ = nullptr;
  QLabel* status_ = nullptr;
  QLabel* verdict_ = nullptr;
  QLabel* figures_ = nullptr;
  QTableWidget* table_ = nullptr;
  QTabWidget* tabs_ = nullptr;
  TimeChartView* tracking_view_ = nullptr;
  TimeChartView* cop_view_[2] = {nullptr, nullptr};
  TimeChartView* force_view_ = nullptr;
  SimTrackingChart* tracking_ = nullptr;
  SimCopChart* cop_[2] = {nullptr, nullptr};
  SimForceChart* force_ = nullptr;
  QPlainTextEdit* summary_ = nullptr;
  GaitGlView* gl_ = nullptr;
  QWidget* gl_box_ = nullptr;  ///< gl_ and its playback bar
  QLabel* gl_message_ = nullptr;
};

}  // namespace gs::ui
