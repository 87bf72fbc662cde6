#include "ui/widgets/engine_runner.hpp"

#include <QVariant>

#include <exception>

namespace gs::ui {

EngineRunner::EngineRunner(QObject* parent) : QObject(parent) {
  static const bool registered = [] {
    qRegisterMetaType<gs::IterationReport>();
    qRegisterMetaType<gs::ui::SolveOutcome>();
    qRegisterMetaType<gs::ui::SweepTick>();
    qRegisterMetaType<gs::ui::SweepOutcome>();
    return true;
  }();
  (void)registered;
}

EngineRunner::~EngineRunner() {
  cancel();
  if (thread_) {
    thread_->wait();
    delete thread_;
    thread_ = nullptr;
  }
}

void EngineRunner::cancel() {
  if (cancel_) cancel_->store(true);
}

void EngineRunner::wait() {
  if (thread_) thread_->wait();
}

template <class Outcome, class Body>
void EngineRunner::startJob(Body body) {
  QThread* thread = QThread::create([body = std::move(body)]() mutable {
    Outcome out;
    try {
      body(out);
    } catch (const std::exception& e) {
      out.error = QString::fromStdString(e.what());
    } catch (...) {
      out.error = QStringLiteral("an unknown error ended the run");
    }
    QThread::currentThread()->setProperty("outcome", QVariant::fromValue(out));
  });
  thread_ = thread;
  // QThread::finished comes from the worker thread as it ends; the lambda runs on this
  // object's (the GUI) thread, queued, so the outcome is handed over after the join and
  // isRunning() is already false in the handlers.
  connect(thread, &QThread::finished, this, [this, thread] {
    thread->wait();
    if (thread_ == thread) thread_ = nullptr;
    const QVariant outcome = thread->property("outcome");
    thread->deleteLater();
    if (outcome.metaType() == QMetaType::fromType<SolveOutcome>()) Q_EMIT solveFinished(outcome.value<SolveOutcome>());
    if (outcome.metaType() == QMetaType::fromType<SweepOutcome>()) Q_EMIT sweepFinished(outcome.value<SweepOutcome>());
    Q_EMIT idle();
  }, Qt::QueuedConnection);
  thread->start();
}

bool EngineRunner::startSolve(const Study& study, const QString& study_dir, std::optional<Eigen::VectorXd> warm) {
  if (thread_) return false;
  cancel_ = std::make_shared<std::atomic<bool>>(false);
  auto cancel = cancel_;
  const std::string dir = study_dir.toStdString();
  startJob<SolveOutcome>([this, study, dir, warm = std::move(warm), cancel](SolveOutcome& out) {
    std::shared_ptr<const PreparedStudy> prepared = PreparedStudy::prepare(study, dir);
    out.prepared = prepared;
    const Eigen::VectorXd P0 = prepared->startingPoint(warm, "warm start");
    auto result = std::make_shared<SolveResult>(solveGait(
        prepared->chain(), prepared->problem(), P0, prepared->study().solver,
        [this](const IterationReport& r) { Q_EMIT solveProgress(r); }, cancel.get()));
    out.view = GaitViewData::from(*prepared, *result);
    out.result = std::move(result);
  });
  return true;
}

bool EngineRunner::startSweep(const Study& study, const QString& study_dir, const SweepSettings& settings) {
  if (thread_) return false;
  cancel_ = std::make_shared<std::atomic<bool>>(false);
  auto cancel = cancel_;
  const std::string dir = study_dir.toStdString();
  startJob<SweepOutcome>([this, study, dir, settings, cancel](SweepOutcome& out) {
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
          Q_EMIT sweepProgress(t);
        },
        cancel.get()));
  });
  return true;
}

}  // namespace gs::ui
