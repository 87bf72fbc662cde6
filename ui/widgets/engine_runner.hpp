#pragma once
// Runs the engine's solver or speed sweep on a worker thread. The engine's progress callbacks
// run on that thread (or the sweep's pool threads) and are posted to the runner's own (GUI)
// thread, which emits the progress signals: every signal of the runner is emitted on the GUI
// thread, so a direct connection or a QSignalSpy never sees a worker thread; a cancel is an
// atomic flag the engine reads at every evaluation (within milliseconds). One run at a time.
// The destructor cancels a run in flight and joins its thread, so closing the app never
// leaves a thread behind.

#include <QObject>
#include <QString>
#include <QThread>

#include <atomic>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

#include "io/study.hpp"
#include "optim/solver.hpp"
#include "run/design_map.hpp"
#include "run/prepared_study.hpp"
#include "run/sweep.hpp"
#include "sim/simulation.hpp"
#include "ui/core/gait_view_data.hpp"

namespace gs::ui {

/// The end of a solve: what was solved, the result, its view; or why it could not run.
struct SolveOutcome {
  std::shared_ptr<const PreparedStudy> prepared;  ///< null if the study could not be prepared
  std::shared_ptr<const SolveResult> result;      ///< null if preparing or solving threw
  GaitViewData view;
  QString error;  ///< set when result is null
  /// The study this result answers, as studyToJson writes it: the document's study when the
  /// run started (for a sweep point, the sweep's base study; for a result file, the study it
  /// holds). The shown result is stale once the document's study differs from it.
  std::string basis_json;
  /// A sweep point: its basis is the sweep's base study with the imposed speed left out
  /// (set to 0 in basis_json), since the speed is the sweep's, not an edit.
  bool sweep_point = false;
  /// Where the result came from, in words for the window ("run of paper.json at 17:02:11",
  /// "sweep point 0.3000 m/s …", "result file …/result.json").
  QString source;
};

/// One finished solve of a sweep, as reported while it runs.
struct SweepTick {
  double speed_mps = 0.0;
  bool feasible = false;
  bool kept = false;
  double cost_J = 0.0;
  QString phase;  ///< "grid", "warm", "refine"
  int solves_done = 0;
};

struct SweepOutcome {
  std::shared_ptr<const PreparedStudy> prepared;
  std::shared_ptr<const SweepResult> result;
  QString error;
  std::string basis_json;  ///< the sweep's base study, imposed speed 0 (SolveOutcome)
  QString source;          ///< "sweep of paper.json at 17:05:40"
};

/// One reported solve of a design map (MapProgress), with the point's figures.
struct MapTick {
  int point = -1;  ///< index in MapResult::points (the first axis fastest)
  QString phase;   ///< "start", "warm", "max-speed", "not posed"
  bool kept = false;
  bool feasible = false;
  QString status;  ///< the solve's status, or "not posed"
  QString error;   ///< why the point could not be posed
  double cost_J = std::numeric_limits<double>::quiet_NaN();
  double half_step_m = std::numeric_limits<double>::quiet_NaN();
  double largest_feasible_speed_mps = std::numeric_limits<double>::quiet_NaN();
  std::optional<MapPointFigures> figures;  ///< of the reported solve (kept or not)
  int solves_done = 0;
};

struct MapOutcome {
  std::shared_ptr<const PreparedStudy> prepared;  ///< the base study
  std::shared_ptr<const MapResult> result;
  QString error;
  std::string basis_json;  ///< the base study (SolveOutcome)
  QString source;          ///< "design study of paper.json at 17:05:40"
  QString study_path;      ///< the base study's file, recorded in an exported map.json
  int jobs = 1;            ///< the threads it ran on (recorded in an exported map.json)
};

/// How far a simulation has come (SimulationProgress).
struct SimTick {
  double t_s = 0.0;      ///< simulated time reached
  double t_end_s = 0.0;  ///< its end (N T_s)
};

/// The end of a simulation of a shown result in MuJoCo (sim/simulation.hpp).
struct SimOutcome {
  std::shared_ptr<const PreparedStudy> prepared;  ///< the result's study (the subject's)
  std::shared_ptr<const SolveResult> result;      ///< the simulated result (the subject's)
  std::shared_ptr<const SimulationResult> sim;    ///< null if it could not run
  QString error;                                  ///< set when sim is null
  QString source;  ///< the simulated result's source (SolveOutcome::source)
};

/// Whether this build can simulate (it was built with MuJoCo, GAITSTUDIO_WITH_MUJOCO).
bool simulationAvailable();

class EngineRunner : public QObject {
  Q_OBJECT
 public:
  explicit EngineRunner(QObject* parent = nullptr);
  ~EngineRunner() override;

  bool isRunning() const { return thread_ != nullptr; }
  /// Starts solving `study` (relative model paths resolved against `study_dir`); false if a
  /// run is already in flight. `warm`: the solver's start (else the study's). `label` names
  /// the study in the outcome's source ("run of LABEL at HH:MM:SS").
  bool startSolve(const Study& study, const QString& study_dir,
                  std::optional<Eigen::VectorXd> warm = std::nullopt, const QString& label = {});
  /// Starts a speed sweep of `study` over `settings`.
  bool startSweep(const Study& study, const QString& study_dir, const SweepSettings& settings,
                  const QString& label = {});
  /// Starts a design map of `study` over `settings` (run/design_map.hpp).
  bool startMap(const Study& study, const QString& study_dir, const MapSettings& settings,
                const QString& label = {}, const QString& study_path = {});
  /// Starts simulating `result` (a solve of `prepared`) in MuJoCo with `options`; `source`
  /// names the result (SimOutcome::source). False if a run is in flight or the build has no
  /// MuJoCo (simulationAvailable()). Empty gains in `options`: the defaults times
  /// `gain_scale` (Kp × s, Kd × √s: the same damping ratio).
  bool startSimulate(std::shared_ptr<const PreparedStudy> prepared,
                     std::shared_ptr<const SolveResult> result, const SimulationOptions& options,
                     double gain_scale = 1.0, const QString& source = {});
  /// Asks the run in flight to stop at its next evaluation (idempotent).
  void cancel();
  /// Blocks until the worker thread has ended (after cancel(), within one evaluation), then
  /// hands its outcome over at once (the finished signal, then idle()), so that afterwards
  /// isRunning() is false.
  void wait();

 Q_SIGNALS:
  /// A run started (the app disables what must wait for it).
  void started();
  void solveProgress(const gs::IterationReport& report);
  void solveFinished(const gs::ui::SolveOutcome& outcome);
  void sweepProgress(const gs::ui::SweepTick& tick);
  void sweepFinished(const gs::ui::SweepOutcome& outcome);
  void mapProgress(const gs::ui::MapTick& tick);
  void mapFinished(const gs::ui::MapOutcome& outcome);
  void simProgress(const gs::ui::SimTick& tick);
  void simFinished(const gs::ui::SimOutcome& outcome);
  /// After either finished signal, once the thread is joined.
  void idle();
  /// post's wake-up, from a worker thread; connected queued to drainMailbox. A signal with no
  /// arguments: Qt's queued event holds nothing of ours, and no functor of ours is destroyed
  /// on the worker.
  void mailboxFilled();

 private:
  /// Runs `body(outcome)` on a new worker thread; what it throws becomes outcome.error.
  template <class Outcome, class Body>
  void startJob(Body body);
  /// Joins the job's thread and emits its outcome; a no-op for a job already finished.
  void finish(unsigned job);
  /// Runs `f` on the runner's thread from any thread (a queued call; dropped with the runner).
  /// `f` and what it holds go through a mailbox under a mutex: the queued call itself holds
  /// nothing, so Qt's slot object, whose reference count ThreadSanitizer cannot see (Qt is not
  /// instrumented), never destroys a payload on the worker after the GUI thread read it.
  template <class F>
  void post(F f) {
    {
      std::lock_guard<std::mutex> lock(mailbox_mutex_);
      mailbox_.emplace_back(std::move(f));
    }
    Q_EMIT mailboxFilled();  // queued to drainMailbox (the constructor connects it)
  }
  /// Runs every posted call, in order (GUI thread).
  void drainMailbox() {
    std::vector<std::function<void()>> calls;
    {
      std::lock_guard<std::mutex> lock(mailbox_mutex_);
      calls.swap(mailbox_);
    }
    for (std::function<void()>& call : calls) call();
  }
  std::mutex mailbox_mutex_;
  std::vector<std::function<void()>> mailbox_;
  void emitOutcome(const SolveOutcome& o) { Q_EMIT solveFinished(o); }
  void emitOutcome(const SweepOutcome& o) { Q_EMIT sweepFinished(o); }
  void emitOutcome(const MapOutcome& o) { Q_EMIT mapFinished(o); }
  void emitOutcome(const SimOutcome& o) { Q_EMIT simFinished(o); }

  QThread* thread_ = nullptr;
  unsigned job_ = 0;  ///< the current job's number (stale finish events carry older ones)
  std::function<void()> hand_over_;  ///< emits the current job's outcome (GUI thread)
  std::shared_ptr<std::atomic<bool>> cancel_;
};

}  // namespace gs::ui

Q_DECLARE_METATYPE(gs::IterationReport)
Q_DECLARE_METATYPE(gs::ui::SolveOutcome)
Q_DECLARE_METATYPE(gs::ui::SweepTick)
Q_DECLARE_METATYPE(gs::ui::SweepOutcome)
Q_DECLARE_METATYPE(gs::ui::MapTick)
Q_DECLARE_METATYPE(gs::ui::MapOutcome)
Q_DECLARE_METATYPE(gs::ui::SimTick)
Q_DECLARE_METATYPE(gs::ui::SimOutcome)
