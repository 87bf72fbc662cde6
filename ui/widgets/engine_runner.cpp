#include "ui/widgets/engine_runner.hpp"

#include <QCoreApplication>
#include <QEvent>
#include <QTime>

#include <cmath>
#include <exception>

#include "io/study.hpp"

namespace gs::ui {

EngineRunner::EngineRunner(QObject* parent) : QObject(parent) {
  connect(this, &EngineRunner::mailboxFilled, this, &EngineRunner::drainMailbox,
          Qt::QueuedConnection);
  static const bool registered = [] {
    qRegisterMetaType<gs::IterationReport>();
    qRegisterMetaType<gs::ui::SolveOutcome>();
    qRegisterMetaType<gs::ui::SweepTick>();
    qRegisterMetaType<gs::ui::SweepOutcome>();
    qRegisterMetaType<gs::ui::MapTick>();
    qRegisterMetaType<gs::ui::MapOutcome>();
    qRegisterMetaType<gs::ui::SimTick>();
    qRegisterMetaType<gs::ui::SimOutcome>();
    return true;
  }();
  (void)registered;
}

EngineRunner::~EngineRunner() {
  cancel();
  if (thread_) {  // joined, not handed over: the receivers may be going too
    thread_->wait();
    delete thread_;
    thread_ = nullptr;
  }
}

void EngineRunner::cancel() {
  if (cancel_) cancel_->store(true);
}

void EngineRunner::wait() {
  if (thread_) finish(job_);
}

void EngineRunner::finish(unsigned job) {
  if (job != job_ || !thread_) return;  // handed over already (by wait()), or a stale event
  QThread* thread = thread_;
  thread->wait();
  thread_ = nullptr;
  const std::function<void()> hand_over = std::move(hand_over_);
  hand_over_ = nullptr;
  // The progress the worker posted before it ended is delivered now, before the outcome (the
  // queued finish of this job among those events is a no-op now that thread_ is null).
  QCoreApplication::sendPostedEvents(this, QEvent::MetaCall);
  thread->deleteLater();
  if (hand_over) hand_over();
  Q_EMIT idle();
}

template <class Outcome, class Body>
void EngineRunner::startJob(Body body) {
  // The outcome lives in a slot shared by the worker (which fills it before it ends) and the
  // hand-over (which reads it after the join): no Qt object is touched from the worker.
  auto slot = std::make_shared<Outcome>();
  QThread* thread = QThread::create([body = std::move(body), slot]() mutable {
    try {
      body(*slot);
    } catch (const std::exception& e) {
      slot->error = QString::fromStdString(e.what());
    } catch (...) {
      slot->error = QStringLiteral("an unknown error ended the run");
    }
  });
  // The runner owns the thread object (its child): one still waiting for deleteLater goes
  // with the runner, and a test can watch the worker end.
  thread->setParent(this);
  thread_ = thread;
  const unsigned job = ++job_;
  hand_over_ = [this, slot] { emitOutcome(*slot); };
  // QThread::finished comes from the worker thread as it ends; queued to this (the GUI)
  // thread, it hands the outcome over after the join, so isRunning() is already false in
  // the handlers.
  connect(
      thread, &QThread::finished, this, [this, job] { finish(job); }, Qt::QueuedConnection);
  thread->start();
  Q_EMIT started();
}

bool EngineRunner::startSolve(const Study& study, const QString& study_dir,
                              std::optional<Eigen::VectorXd> warm, const QString& label) {
  if (thread_) return false;
  cancel_ = std::make_shared<std::atomic<bool>>(false);
  auto cancel = cancel_;
  const std::string dir = study_dir.toStdString();
  const QString source = tr("run of %1 at %2")
                             .arg(label.isEmpty() ? tr("the study") : label,
                                  QTime::currentTime().toString("HH:mm:ss"));
  startJob<SolveOutcome>(
      [this, study, dir, warm = std::move(warm), cancel, source](SolveOutcome& out) {
        out.basis_json = studyToJson(study);
        out.source = source;
        std::shared_ptr<const PreparedStudy> prepared = PreparedStudy::prepare(study, dir);
        out.prepared = prepared;
        const Eigen::VectorXd P0 = prepared->startingPoint(warm, "warm start");
        auto result = std::make_shared<SolveResult>(solveGait(
            prepared->chain(), prepared->problem(), P0, prepared->study().solver,
            [this](const IterationReport& r) { post([this, r] { Q_EMIT solveProgress(r); }); },
            cancel.get()));
        out.view = GaitViewData::from(*prepared, *result);
        out.result = std::move(result);
      });
  return true;
}

bool EngineRunner::startSweep(const Study& study, const QString& study_dir,
                              const SweepSettings& settings, const QString& label) {
  if (thread_) return false;
  cancel_ = std::make_shared<std::atomic<bool>>(false);
  auto cancel = cancel_;
  const std::string dir = study_dir.toStdString();
  const QString source = tr("sweep of %1 at %2")
                             .arg(label.isEmpty() ? tr("the study") : label,
                                  QTime::currentTime().toString("HH:mm:ss"));
  startJob<SweepOutcome>([this, study, dir, settings, cancel, source](SweepOutcome& out) {
    Study basis = study;
    basis.problem.imposed_speed_mps = 0.0;  // each point has the sweep's own
    out.basis_json = studyToJson(basis);
    out.source = source;
    std::shared_ptr<const PreparedStudy> prepared = PreparedStudy::prepare(study, dir);
    out.prepared = prepared;
    int done = 0;
    out.result = std::make_shared<SweepResult>(runSpeedSweep(
        *prepared, settings,
        [this, &done](const SweepPoint& p, bool kept, const char* phase) {
          SweepTick t;
          t.speed_mps = p.speed_mps;
          t.feasible = p.feasible;
          t.kept = kept;
          t.cost_J = p.result.evaluation.cost_J;
          t.phase = QString::fromLatin1(phase);
          t.solves_done = ++done;
          post([this, t] { Q_EMIT sweepProgress(t); });
        },
        cancel.get()));
  });
  return true;
}

bool EngineRunner::startMap(const Study& study, const QString& study_dir,
                            const MapSettings& settings, const QString& label,
                            const QString& study_path) {
  if (thread_) return false;
  cancel_ = std::make_shared<std::atomic<bool>>(false);
  auto cancel = cancel_;
  const std::string dir = study_dir.toStdString();
  const QString source = tr("design study of %1 at %2")
                             .arg(label.isEmpty() ? tr("the study") : label,
                                  QTime::currentTime().toString("HH:mm:ss"));
  startJob<MapOutcome>([this, study, dir, settings, cancel, source, study_path](MapOutcome& out) {
    out.basis_json = studyToJson(study);
    out.source = source;
    out.study_path = study_path;
    out.jobs = settings.jobs;
    std::shared_ptr<const PreparedStudy> prepared = PreparedStudy::prepare(study, dir);
    out.prepared = prepared;
    const int n0 = static_cast<int>(settings.axes.at(0).values.size());
    int done = 0;
    out.result = std::make_shared<MapResult>(runDesignMap(
        *prepared, settings,
        [this, &done, n0](const MapPoint& p, bool kept, const char* phase,
                          const PreparedStudy* point_study) {
          MapTick t;
          t.point = p.index[0] + (p.index.size() > 1 ? p.index[1] * n0 : 0);
          t.phase = QString::fromLatin1(phase);
          t.kept = kept;
          t.feasible = p.solve.feasible;
          t.error = QString::fromStdString(p.error);
          t.status = p.error.empty() ? QString::fromLatin1(toString(p.solve.result.status))
                                     : QStringLiteral("not posed");
          t.largest_feasible_speed_mps = p.largest_feasible_speed_mps;
          if (point_study) {
            t.cost_J = p.solve.result.evaluation.cost_J;
            t.half_step_m = p.solve.result.evaluation.step.half_step_length_m;
            t.figures = mapPointFigures(*point_study, p);
          }
          t.solves_done = t.phase == QLatin1String("not posed") ? done : ++done;
          post([this, t] { Q_EMIT mapProgress(t); });
        },
        cancel.get()));
  });
  return true;
}

bool simulationAvailable() {
#if GAITSTUDIO_HAS_MUJOCO
  return true;
#else
  return false;
#endif
}

bool EngineRunner::startSimulate(std::shared_ptr<const PreparedStudy> prepared,
                                 std::shared_ptr<const SolveResult> result,
                                 const SimulationOptions& options, double gain_scale,
                                 const QString& source) {
  if (thread_ || !prepared || !result || !simulationAvailable()) return false;
  cancel_ = std::make_shared<std::atomic<bool>>(false);
  auto cancel = cancel_;
  startJob<SimOutcome>(
      [this, prepared, result, options, gain_scale, cancel, source](SimOutcome& out) {
        out.prepared = prepared;
        out.result = result;
        out.source = source;
#if GAITSTUDIO_HAS_MUJOCO
        SimulationOptions o = options;
        if (o.kp_Nm_per_rad.empty() && o.kd_Nms_per_rad.empty() && gain_scale != 1.0) {
          if (!(gain_scale > 0) || !std::isfinite(gain_scale))
            throw std::invalid_argument("the gain scale must be a positive number");
          const SimulationGains g =
              defaultSimulationGains(*prepared, *result, o.timestep_s, o.armature_kgm2);
          for (double kp : g.kp_Nm_per_rad) o.kp_Nm_per_rad.push_back(gain_scale * kp);
          for (double kd : g.kd_Nms_per_rad) o.kd_Nms_per_rad.push_back(std::sqrt(gain_scale) * kd);
        }
        // About every 10 ms of simulated time; the GUI is told at most every 20 ms of it.
        double last_posted = -1.0;
        out.sim = std::make_shared<SimulationResult>(simulateGait(
            *prepared, *result, o, [this, cancel, &last_posted](double t, double t_end) {
              if (t - last_posted >= 0.02 || t >= t_end) {
                last_posted = t;
                const SimTick tick{t, t_end};
                post([this, tick] { Q_EMIT simProgress(tick); });
              }
              return !cancel->load();
            }));
#else
        (void)this;
        (void)options;
        (void)gain_scale;
        (void)cancel;
        throw std::runtime_error(
            "this build of GaitStudio has no MuJoCo (GAITSTUDIO_WITH_MUJOCO=OFF)");
#endif
      });
  return true;
}

}  // namespace gs::ui
