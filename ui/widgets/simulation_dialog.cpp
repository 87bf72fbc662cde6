#include "ui/widgets/simulation_dialog.hpp"

#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFontDatabase>
#include <QGuiApplication>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QScreen>
#include <QSettings>
#include <QSpinBox>
#include <QSplitter>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

#include "io/atomic_file.hpp"
#include "ui/charts/chart_export.hpp"
#include "ui/charts/sim_charts.hpp"
#include "ui/charts/time_chart_view.hpp"
#include "ui/render/gait_gl_view.hpp"
#include "ui/widgets/result_views.hpp"

namespace gs::ui {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

TimeChartView* makeView(QWidget* parent, const QString& name) {
  auto* v = new TimeChartView(parent);
  v->setObjectName(name);
  v->setRenderHint(QPainter::Antialiasing);
  v->setMinimumHeight(140);
  return v;
}

/// Replaces the chart a view shows, deleting the old one (QChartView only releases it).
void replaceChart(QChartView* view, QChart* chart) {
  QChart* old = view->chart();
  if (auto* tv = qobject_cast<TimeChartView*>(view)) tv->forgetZoom();
  view->setChart(chart);
  delete old;
}

QDoubleSpinBox* scaleBox(QWidget* parent, const QString& name, double lo, double hi,
                         const QString& tip) {
  auto* b = new QDoubleSpinBox(parent);
  b->setObjectName(name);
  b->setRange(lo, hi);
  b->setDecimals(2);
  b->setSingleStep(0.05);
  b->setValue(1.0);
  b->setPrefix(QStringLiteral("× "));
  b->setToolTip(tip);
  return b;
}

/// The trace as the 3D view plays it: the simulated robot, the plan as its ghost, MuJoCo's
/// contact force at its CoP.
RecordedWalk recordedWalkOf(const SimulationTrace& tr) {
  RecordedWalk w;
  w.t_s = tr.t_s;
  w.half_step = tr.step;
  w.stance = tr.stance;
  w.X_W_trunk = tr.X_W_trunk;
  w.q_rad = tr.q_rad;
  w.X_W_trunk_ghost = tr.X_W_trunk_planned;
  w.q_ghost_rad = tr.q_ref_rad;
  w.cop_stance_m = tr.cop_sole_m;
  w.force_stance_N = tr.force_sole_N;
  if (w.force_stance_N.size() != w.cop_stance_m.size()) {
    w.cop_stance_m.clear();
    w.force_stance_N.clear();
  }
  return w;
}

QString headline(const SimulationReport& r) {
  if (!r.completed)
    return QObject::tr("Cancelled at t = %1 s, after %2 of %3 half steps")
        .arg(r.simulated_time_s, 0, 'f', 3)
        .arg(r.steps_walked)
        .arg(r.steps_requested);
  if (r.walked_all)
    return QObject::tr("Walked %1 of %2 half steps").arg(r.steps_walked).arg(r.steps_requested);
  const QString reason = QString::fromStdString(r.fall_reason);
  return QObject::tr("Fell at t = %1 s, after %2 of %3 half steps%4")
      .arg(r.fall_time_s.value_or(r.simulated_time_s), 0, 'f', 3)
      .arg(r.steps_walked)
      .arg(r.steps_requested)
      .arg(reason.isEmpty() ? QString() : QObject::tr(", because %1").arg(reason));
}

QString figuresOf(const SimulationReport& r) {
  QStringList f;
  f << QObject::tr("distance %1 m of %2 m planned")
           .arg(r.reached_distance_m, 0, 'f', 3)
           .arg(r.planned_distance_m, 0, 'f', 3);
  f << QObject::tr("direction of travel %1° (plan %2°)")
           .arg(r.reached_direction_rad * kRadToDeg, 0, 'f', 1)
           .arg(r.planned_direction_rad * kRadToDeg, 0, 'f', 1);
  f << QObject::tr("lateral %1 mm").arg(1000 * r.lateral_deviation_m, 0, 'f', 1);
  f << QObject::tr("max slip %1 mm").arg(1000 * r.max_slip_m, 0, 'f', 1);
  f << QObject::tr("CoP vs plan: RMS %1 mm, peak %2 mm")
           .arg(1000 * r.cop_rms_difference_m, 0, 'f', 1)
           .arg(1000 * r.cop_peak_difference_m, 0, 'f', 1);
  f << QObject::tr("normal force vs plan: RMS %1 N, peak %2 N")
           .arg(r.force_rms_difference_N, 0, 'f', 2)
           .arg(r.force_peak_difference_N, 0, 'f', 2);
  f << QObject::tr("stance foot unloaded %1 %").arg(100 * r.stance_unloaded_fraction, 0, 'f', 1);
  f << QObject::tr("torques clipped %1 %").arg(100 * r.clipped_fraction, 0, 'f', 2);
  f << QObject::tr("%1 s simulated in %2 s")
           .arg(r.simulated_time_s, 0, 'f', 3)
           .arg(r.wall_time_s, 0, 'f', 2);
  return f.join(QStringLiteral(" · "));
}

}  // namespace

SimulationDialog::SimulationDialog(EngineRunner* runner, QWidget* parent)
    : QDialog(parent), runner_(runner) {
  setObjectName("SimulationDialog");
  setWindowTitle(tr("Simulate in MuJoCo"));
  // 1320x880, or less on a smaller screen (a 1366x768 laptop keeps the buttons on it).
  QSize size(1320, 880);
  if (const QScreen* screen = QGuiApplication::primaryScreen();
      screen && QGuiApplication::platformName() != QLatin1String("offscreen")) {
    const QRect avail = screen->availableGeometry();
    size = size.boundedTo(QSize(avail.width() - 16, avail.height() - 40));
  }
  resize(size);
  auto* layout = new QVBoxLayout(this);
  subject_label_ = new QLabel(this);
  subject_label_->setObjectName("simSubject");
  subject_label_->setWordWrap(true);
  layout->addWidget(subject_label_);
  previous_ = new QLabel(this);
  previous_->setObjectName("simPrevious");
  previous_->setWordWrap(true);
  previous_->setContentsMargins(8, 4, 8, 4);
  previous_->setStyleSheet(QStringLiteral("QLabel { background: #fbe3c4; color: #5a2d00; }"));
  previous_->hide();
  layout->addWidget(previous_);

  // The options on one row, each labelled with its unit.
  auto* opts = new QHBoxLayout;
  auto addOption = [this, opts](const QString& label, QWidget* w) {
    auto* l = new QLabel(label, this);
    l->setBuddy(w);
    opts->addWidget(l);
    opts->addWidget(w);
    opts->addSpacing(12);
  };
  steps_ = new QSpinBox(this);
  steps_->setObjectName("simSteps");
  // The trace keeps every MuJoCo step (sim.csv's rate): 100 half steps are a minute of
  // walking and some 150 MB; longer runs are for gaitstudio-cli simulate.
  steps_->setRange(1, 100);
  steps_->setValue(4);
  steps_->setToolTip(
      tr("Half steps (footfalls) to walk, each the mirror of the last (up to "
         "100 here; gaitstudio-cli simulate --steps walks up to 1000)"));
  addOption(tr("&Half steps"), steps_);
  friction_ = scaleBox(this, "simFriction", 0.05, 10.0,
                       tr("The friction coefficient μ in MuJoCo: this times the study's"));
  addOption(tr("&Friction μ"), friction_);
  trunk_mass_ =
      scaleBox(this, "simTrunkMass", 0.1, 10.0,
               tr("The trunk body's mass and inertia in MuJoCo times this (1.10: 10 % more)"));
  addOption(tr("&Trunk mass"), trunk_mass_);
  delay_ = new QDoubleSpinBox(this);
  delay_->setObjectName("simDelay");
  delay_->setRange(0.0, 200.0);
  delay_->setDecimals(1);
  delay_->setSuffix(tr(" ms"));
  delay_->setToolTip(tr("The torque applied at t is the one computed at t − delay"));
  addOption(tr("Actuator &delay"), delay_);
  armature_ = new QDoubleSpinBox(this);
  armature_->setObjectName("simArmature");
  armature_->setRange(0.0, 1.0);
  armature_->setDecimals(6);
  armature_->setSingleStep(1e-5);
  armature_->setSuffix(tr(" kg m²"));
  armature_->setToolTip(
      tr("Rotor inertia at each leg hinge (a geared servo's reflected inertia); "
         "0: none, as the plan assumes"));
  addOption(tr("&Armature"), armature_);
  gains_ = scaleBox(this, "simGains", 0.01, 100.0,
                    tr("The default PD gains (docs/simulation.md, \"Gains\": Kp = 8 m g h, Kd "
                       "critically damped per joint) scaled: Kp × s, Kd × √s (the same damping "
                       "ratio). The gains used are in the table's Kp and Kd columns."));
  addOption(tr("&Gains"), gains_);
  opts->addStretch(1);
  layout->addLayout(opts);

  auto* buttons = new QHBoxLayout;
  run_ = new QPushButton(tr("Run simulation"), this);
  run_->setObjectName("runSimulation");
  run_->setDefault(true);
  cancel_ = new QPushButton(tr("Cancel"), this);
  cancel_->setObjectName("cancelSimulation");
  export_ = new QPushButton(tr("Export…"), this);
  export_->setObjectName("exportSimulation");
  export_->setToolTip(
      tr("Write sim.json and sim.csv as gaitstudio-cli simulate does, and the plots as PNG "
         "and SVG (sim-tracking-error, sim-cop-x, sim-cop-y, sim-normal-force)"));
  auto* close = new QPushButton(tr("Close"), this);
  close->setToolTip(tr("Hide the dialog (a simulation in progress goes on)"));
  bar_ = new QProgressBar(this);
  bar_->setObjectName("simProgress");
  bar_->setRange(0, 1000);
  bar_->setValue(0);
  bar_->setTextVisible(true);
  bar_->setFormat(QString());
  buttons->addWidget(run_);
  buttons->addWidget(cancel_);
  buttons->addWidget(bar_, 1);
  buttons->addWidget(export_);
  buttons->addWidget(close);
  layout->addLayout(buttons);
  status_ = new QLabel(this);
  status_->setObjectName("simStatus");
  status_->setWordWrap(true);
  layout->addWidget(status_);

  verdict_ = new QLabel(this);
  verdict_->setObjectName("simVerdict");
  verdict_->setWordWrap(true);
  verdict_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  QFont big = verdict_->font();
  big.setPointSizeF(big.pointSizeF() * 1.35);
  big.setBold(true);
  verdict_->setFont(big);
  layout->addWidget(verdict_);
  figures_ = new QLabel(this);
  figures_->setObjectName("simFigures");
  figures_->setWordWrap(true);
  figures_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(figures_);

  // The 3D view on the left, the numbers and plots on the right.
  auto* split = new QSplitter(Qt::Horizontal, this);
  auto* three = new QWidget(split);
  auto* tl = new QVBoxLayout(three);
  tl->setContentsMargins(0, 0, 0, 0);
  if (ResultViews::openGlAvailable()) {
    // The view and its playback bar, hidden until there is a simulation to play.
    gl_box_ = new QWidget(three);
    auto* gl_layout = new QVBoxLayout(gl_box_);
    gl_layout->setContentsMargins(0, 0, 0, 0);
    gl_ = new GaitGlView(gl_box_);
    gl_->setObjectName("simGlView");
    gl_->setMinimumSize(320, 240);
    gl_layout->addWidget(gl_, 1);
    gl_layout->addWidget(new GaitPlaybackBar(gl_, gl_box_, true));
    tl->addWidget(gl_box_, 1);
    connect(gl_, &GaitGlView::timeChanged, this, [this](double t) { setTime(t); });
  }
  gl_message_ = new QLabel(three);
  gl_message_->setWordWrap(true);
  gl_message_->setAlignment(Qt::AlignCenter);
  if (!gl_)
    gl_message_->setText(
        tr("The 3D view needs OpenGL 3.3, which the '%1' platform does not provide.")
            .arg(QGuiApplication::platformName()));
  gl_message_->setVisible(!gl_);
  tl->addWidget(gl_message_);
  split->addWidget(three);

  tabs_ = new QTabWidget(split);
  tabs_->setObjectName("simTabs");
  auto* tracking = new QSplitter(Qt::Vertical, tabs_);
  table_ = new QTableWidget(0, 8, tracking);
  table_->setObjectName("simJoints");
  table_->setHorizontalHeaderLabels({tr("joint"), tr("Kp\n(N m/rad)"), tr("Kd\n(N m s/rad)"),
                                     tr("RMS error\n(deg)"), tr("peak error\n(deg)"),
                                     tr("RMS τ − τ_plan\n(N m)"), tr("peak τ / limit\n(N m)"),
                                     tr("clipped\n(%)")});
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->verticalHeader()->setDefaultSectionSize(table_->fontMetrics().height() + 6);
  tracking_view_ = makeView(tracking, "simTrackingView");
  tracking->addWidget(table_);
  tracking->addWidget(tracking_view_);
  tracking->setStretchFactor(1, 1);
  // All twelve rows, the chart below them.
  tracking->setSizes(
      {12 * (table_->fontMetrics().height() + 6) + 2 * table_->fontMetrics().height() + 30, 420});
  tabs_->addTab(tracking, tr("Tracking"));
  auto* contact = new QSplitter(Qt::Vertical, tabs_);
  cop_view_[0] = makeView(contact, "simCopXView");
  cop_view_[1] = makeView(contact, "simCopYView");
  force_view_ = makeView(contact, "simForceView");
  for (QChartView* v : {cop_view_[0], cop_view_[1], force_view_}) contact->addWidget(v);
  tabs_->addTab(contact, tr("Contact: CoP and force"));
  summary_ = new QPlainTextEdit(tabs_);
  summary_->setObjectName("simSummary");
  summary_->setReadOnly(true);
  summary_->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  summary_->setLineWrapMode(QPlainTextEdit::NoWrap);
  tabs_->addTab(summary_, tr("Summary"));
  split->addWidget(tabs_);
  split->setStretchFactor(0, 5);
  split->setStretchFactor(1, 6);
  tabs_->setMinimumWidth(480);
  split->setSizes({520, 800});  // the joint table whole, the 3D view beside it
  layout->addWidget(split, 1);
  for (TimeChartView* v : {tracking_view_, cop_view_[0], cop_view_[1], force_view_})
    connect(v, &TimeChartView::timeClicked, this, [this](double t) { setTime(t); });

  connect(close, &QPushButton::clicked, this, &QDialog::close);
  connect(run_, &QPushButton::clicked, this, [this] { start(); });
  connect(cancel_, &QPushButton::clicked, this, &SimulationDialog::cancel);
  connect(export_, &QPushButton::clicked, this, [this] {
    QSettings settings;
    const QString from = settings.value("exportFolder", QDir::homePath()).toString();
    const QString dir =
        QFileDialog::getExistingDirectory(this, tr("Export the simulation into"), from);
    if (dir.isEmpty()) return;
    settings.setValue("exportFolder", dir);
    exportTo(dir);
  });
  connect(runner_, &EngineRunner::simProgress, this, &SimulationDialog::onTick);
  connect(runner_, &EngineRunner::simFinished, this, &SimulationDialog::onFinished);
  connect(runner_, &EngineRunner::idle, this, &SimulationDialog::updateButtons);
  connect(runner_, &EngineRunner::started, this, &SimulationDialog::updateButtons);
  clearShown();
  updateSubjectLabel();
  updateButtons();
}

void SimulationDialog::setSteps(int n) {
  steps_->setValue(n);
}
void SimulationDialog::setFrictionScale(double s) {
  friction_->setValue(s);
}
void SimulationDialog::setTrunkMassScale(double s) {
  trunk_mass_->setValue(s);
}
void SimulationDialog::setActuatorDelay_ms(double ms) {
  delay_->setValue(ms);
}
void SimulationDialog::setArmature_kgm2(double a) {
  armature_->setValue(a);
}
void SimulationDialog::setGainScale(double s) {
  gains_->setValue(s);
}

SimulationOptions SimulationDialog::options() const {
  SimulationOptions o;
  o.steps = steps_->value();
  o.friction_scale = friction_->value();
  o.trunk_mass_scale = trunk_mass_->value();
  o.actuator_delay_s = delay_->value() / 1000.0;
  o.armature_kgm2 = armature_->value();
  return o;
}

QStringList SimulationDialog::plotNames() {
  return {QStringLiteral("sim-tracking-error"), QStringLiteral("sim-cop-x"),
          QStringLiteral("sim-cop-y"), QStringLiteral("sim-normal-force")};
}

bool SimulationDialog::showsPreviousResult() const {
  return shown_.sim && shown_.result != subject_.result;
}

void SimulationDialog::setSubject(const SolveOutcome& subject, bool stale) {
  subject_ = subject;
  subject_stale_ = stale;
  updateSubjectLabel();
  updateButtons();
}

void SimulationDialog::clearResults() {
  subject_ = SolveOutcome{};
  subject_stale_ = false;
  clearShown();
  updateSubjectLabel();
  updateButtons();
}

void SimulationDialog::updateSubjectLabel() {
  if (!subject_.result) {
    subject_label_->setText(tr("No result to simulate: optimise the study or open a result."));
  } else {
    subject_label_->setText(
        tr("Simulating the result of the %1%2: %3, half step %4 m in %5 s.")
            .arg(subject_.source.isEmpty() ? tr("solve") : subject_.source.toHtmlEscaped(),
                 subject_stale_ ? tr(" (<b>stale</b>: not the study in the editor)") : QString(),
                 QString::fromStdString(subject_.view.status))
            .arg(subject_.view.half_step_length_m, 0, 'f', 4)
            .arg(subject_.view.step_duration_s, 0, 'f', 4));
  }
  if (showsPreviousResult()) {
    previous_->setText(
        tr("<b>Previous result</b> — the simulation below is of the %1, not of the result the "
           "main window shows now. <b>Run simulation</b> simulates the shown one.")
            .arg(shown_.source.isEmpty() ? tr("previous result") : shown_.source.toHtmlEscaped()));
    previous_->show();
  } else {
    previous_->hide();
  }
}

void SimulationDialog::updateButtons() {
  const bool busy = runner_->isRunning();
  const bool gait = subject_.result && subject_.prepared && !subject_.view.empty();
  run_->setEnabled(!busy && gait && simulationAvailable());
  run_->setToolTip(!simulationAvailable()
                       ? tr("This build of GaitStudio has no MuJoCo (GAITSTUDIO_WITH_MUJOCO=OFF)")
                   : !gait ? tr("The main window shows no gait to simulate")
                   : busy  ? tr("Another run is in progress")
                           : tr("Simulate the shown result with these options"));
  cancel_->setEnabled(busy && mine_);
  export_->setEnabled(shown_.sim != nullptr && !mine_);
}

bool SimulationDialog::start() {
  if (!simulationAvailable()) {
    status_->setText(tr("This build of GaitStudio has no MuJoCo (GAITSTUDIO_WITH_MUJOCO=OFF)."));
    return false;
  }
  if (!subject_.result || !subject_.prepared || subject_.view.empty()) {
    status_->setText(tr("There is no gait to simulate: optimise the study or open a result."));
    return false;
  }
  if (runner_->isRunning()) {
    status_->setText(tr("Another run is in progress."));
    return false;
  }
  const SimulationOptions o = options();
  if (!runner_->startSimulate(subject_.prepared, subject_.result, o, gains_->value(),
                              subject_.source))
    return false;
  mine_ = true;
  ticks_ = 0;
  running_view_ = subject_.view;
  bar_->setValue(0);
  const double t_end = o.steps * subject_.view.step_duration_s;
  bar_->setFormat(tr("0.000 s of %1 s simulated").arg(t_end, 0, 'f', 3));
  status_->setText(tr("Simulating %1 half steps in MuJoCo…").arg(o.steps));
  updateButtons();
  return true;
}

void SimulationDialog::cancel() {
  if (mine_ && runner_->isRunning()) {
    runner_->cancel();
    status_->setText(tr("Cancelling…"));
  }
}

void SimulationDialog::onTick(const SimTick& t) {
  if (!mine_) return;
  ++ticks_;
  const double frac = t.t_end_s > 0 ? std::clamp(t.t_s / t.t_end_s, 0.0, 1.0) : 0.0;
  bar_->setValue(static_cast<int>(std::lround(1000 * frac)));
  bar_->setFormat(tr("%1 s of %2 s simulated").arg(t.t_s, 0, 'f', 3).arg(t.t_end_s, 0, 'f', 3));
}

void SimulationDialog::onFinished(const SimOutcome& o) {
  if (!mine_) return;
  mine_ = false;
  if (!o.sim) {
    status_->setText(tr("The simulation could not run: %1").arg(o.error));
    updateButtons();
    Q_EMIT simulationFinished();
    return;
  }
  shown_view_ = running_view_;
  showSimulation(o);
  status_->setText(o.sim->report.completed
                       ? tr("Done. Click a plot or drag the 3D view's slider to move the time.")
                       : tr("Cancelled; showing what was simulated."));
  Q_EMIT simulationFinished();
}

void SimulationDialog::clearShown() {
  shown_ = SimOutcome{};
  shown_view_ = GaitViewData{};
  tracking_ = nullptr;
  cop_[0] = cop_[1] = nullptr;
  force_ = nullptr;
  for (TimeChartView* v : {tracking_view_, cop_view_[0], cop_view_[1], force_view_})
    replaceChart(v, new QChart);
  table_->setRowCount(0);
  summary_->clear();
  verdict_->setText(tr("No simulation yet."));
  verdict_->setStyleSheet(QStringLiteral("QLabel { color: #555555; }"));
  figures_->clear();
  bar_->setValue(0);
  bar_->setFormat(QString());
  if (gl_) {
    gl_->setRecordedWalk(RecordedWalk{});
    gl_box_->hide();
    gl_message_->setText(
        tr("The simulated walk plays here, with the plan as a translucent "
           "ghost, once a simulation has run."));
    gl_message_->show();
  }
  previous_->hide();
}

void SimulationDialog::showSimulation(const SimOutcome& o) {
  shown_ = o;
  const SimulationResult& sim = *o.sim;
  const SimulationReport& r = sim.report;
  verdict_->setText(headline(r));
  verdict_->setStyleSheet(!r.completed   ? QStringLiteral("QLabel { color: #555555; }")
                          : r.walked_all ? QStringLiteral("QLabel { color: #1b7a2f; }")
                                         : QStringLiteral("QLabel { color: #b3261e; }"));
  verdict_->setToolTip(QString::fromStdString(r.verdict));
  figures_->setText(figuresOf(r));
  bar_->setValue(r.completed ? 1000 : bar_->value());
  bar_->setFormat(tr("%1 s simulated").arg(r.simulated_time_s, 0, 'f', 3));

  table_->setRowCount(static_cast<int>(r.joints.size()));
  for (int i = 0; i < static_cast<int>(r.joints.size()); ++i) {
    const JointTracking& j = r.joints[static_cast<std::size_t>(i)];
    auto cell = [&](int c, const QString& text) {
      auto* item = new QTableWidgetItem(text);
      if (c > 0) item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      table_->setItem(i, c, item);
    };
    cell(0, QString::fromStdString(j.joint));
    cell(1, QString::number(j.kp_Nm_per_rad, 'g', 4));
    cell(2, QString::number(j.kd_Nms_per_rad, 'g', 4));
    cell(3, QString::number(j.rms_error_rad * kRadToDeg, 'f', 2));
    cell(4, QString::number(j.peak_error_rad * kRadToDeg, 'f', 2));
    cell(5, QString::number(j.rms_torque_difference_Nm, 'f', 3));
    cell(6, QStringLiteral("%1 / %2")
                .arg(j.peak_applied_torque_Nm, 0, 'f', 3)
                .arg(j.effort_limit_Nm, 0, 'f', 3));
    cell(7, QString::number(100 * j.clipped_fraction, 'f', 2));
    table_->item(i, 0)->setForeground(chart_style::jointColour(i));
  }
#if GAITSTUDIO_HAS_MUJOCO
  summary_->setPlainText(QString::fromStdString(simulationSummary(sim)) + "\n" +
                         QString::fromStdString(sim.gains.how));
#endif

  const double duration = r.steps_requested * shown_view_.step_duration_s;
  tracking_ = new SimTrackingChart(sim, duration);
  cop_[0] = new SimCopChart(sim, 0, duration, shown_view_.sole_length_m, shown_view_.sole_width_m);
  cop_[1] = new SimCopChart(sim, 1, duration, shown_view_.sole_length_m, shown_view_.sole_width_m);
  force_ = new SimForceChart(sim, duration, shown_view_.weight_N);
  replaceChart(tracking_view_, tracking_);
  replaceChart(cop_view_[0], cop_[0]);
  replaceChart(cop_view_[1], cop_[1]);
  replaceChart(force_view_, force_);

  if (gl_) {
    try {
      std::string key = o.prepared->urdfPath();
      for (const LockedJoint& l : o.prepared->biped().locked)
        key += "|" + l.name + "=" + std::to_string(l.value);
      if (key != scene_key_) {
        std::vector<std::string> warnings;
        gl_->setScene(RobotScene::load(o.prepared->model(), &warnings));
        scene_key_ = key;
      }
      gl_->setGait(shown_view_);
      gl_->setHalfSteps(r.steps_requested);
      gl_->setRecordedWalk(recordedWalkOf(sim.trace));
      gl_message_->hide();
      gl_box_->show();
    } catch (const std::exception& e) {
      scene_key_.clear();
      gl_message_->setText(
          tr("Cannot play the simulation: %1").arg(QString::fromStdString(e.what())));
      gl_message_->show();
    }
  }
  updateSubjectLabel();
  updateButtons();
  setTime(0.0);
}

void SimulationDialog::setTime(double t_s) {
  time_s_ = t_s;
  for (TimeChart* c : std::initializer_list<TimeChart*>{tracking_, cop_[0], cop_[1], force_}) {
    if (c) c->setCursorTime(t_s);
  }
  if (gl_ && gl_->time_s() != t_s) gl_->setTime(t_s);
}

QStringList SimulationDialog::exportTo(const QString& dir) {
  if (!shown_.sim || !shown_.prepared) {
    status_->setText(tr("Nothing to export yet: run a simulation first."));
    return {};
  }
  try {
    std::vector<std::pair<std::string, std::string>> files;
    auto path = [&](const QString& name) { return QDir(dir).filePath(name).toStdString(); };
#if GAITSTUDIO_HAS_MUJOCO
    files.emplace_back(path("sim.json"), simulationJson(*shown_.prepared, *shown_.sim));
    files.emplace_back(path("sim.csv"), simulationCsv(*shown_.sim));
#endif
    const QStringList names = plotNames();
    QChart* charts[4] = {tracking_, cop_[0], cop_[1], force_};
    for (int i = 0; i < 4; ++i) {
      if (!charts[i]) continue;
      for (ExportFormat f : {ExportFormat::Png, ExportFormat::Svg}) {
        ExportOptions opts;
        opts.title = names[i];
        const QByteArray bytes = renderChart(*charts[i], f, opts);
        files.emplace_back(path(names[i] + fileSuffix(f)), bytes.toStdString());
      }
    }
    QDir().mkpath(dir);
    writeFilesAtomically(files);
    QStringList written;
    for (const auto& f : files) written << QString::fromStdString(f.first);
    status_->setText(
        tr("Wrote %1 files into %2.").arg(written.size()).arg(QDir::toNativeSeparators(dir)));
    return written;
  } catch (const std::exception& e) {
    status_->setText(tr("Cannot export the simulation: %1").arg(QString::fromStdString(e.what())));
    return {};
  }
}

}  // namespace gs::ui
