#include "ui/widgets/sweep_dialog.hpp"

#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QSpinBox>
#include <QTableWidget>
#include <QThread>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

#include "io/atomic_file.hpp"
#include "io/study.hpp"
#include "run/result.hpp"
#include "run/sweep_file.hpp"
#include "ui/charts/chart_export.hpp"
#include "ui/charts/sweep_chart.hpp"
#include "ui/widgets/study_document.hpp"

#include <QChartView>

namespace gs::ui {

SweepDialog::SweepDialog(StudyDocument* doc, EngineRunner* runner, QWidget* parent)
    : QDialog(parent), doc_(doc), runner_(runner) {
  setObjectName("SweepDialog");
  setWindowTitle(tr("Velocity sweep"));
  resize(900, 650);
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  auto spin = [this](double lo, double hi, double value, double step, int decimals,
                     const QString& suffix) {
    auto* s = new QDoubleSpinBox(this);
    s->setRange(lo, hi);
    s->setDecimals(decimals);
    s->setSingleStep(step);
    s->setValue(value);
    s->setSuffix(suffix);
    return s;
  };
  from_ = spin(0.001, 10.0, 0.10, 0.01, 3, tr(" m/s"));
  to_ = spin(0.001, 10.0, 0.40, 0.01, 3, tr(" m/s"));
  step_ = spin(0.001, 5.0, 0.02, 0.005, 3, tr(" m/s"));
  jobs_ = new QSpinBox(this);
  jobs_->setRange(1, 64);
  jobs_->setValue(std::max(1, QThread::idealThreadCount()));
  refine_ = new QSpinBox(this);
  refine_->setRange(0, 20);
  refine_->setValue(SweepSettings{}.refine_steps);
  form->addRow(tr("From"), from_);
  form->addRow(tr("To"), to_);
  form->addRow(tr("Step"), step_);
  form->addRow(tr("Threads"), jobs_);
  form->addRow(tr("Refinement rounds past the last feasible speed"), refine_);
  refine_->setToolTip(
      tr("Each round solves %1 speeds side by side between the largest feasible speed and the "
         "next one, and narrows that bracket to 1/%2.")
          .arg(SweepSettings{}.refine_points)
          .arg(SweepSettings{}.refine_points + 1));
  layout->addLayout(form);
  auto* buttons = new QHBoxLayout;
  run_ = new QPushButton(tr("Run sweep"), this);
  run_->setObjectName("runSweep");
  cancel_ = new QPushButton(tr("Cancel"), this);
  cancel_->setObjectName("cancelSweep");
  export_ = new QPushButton(tr("Export…"), this);
  export_->setObjectName("exportSweep");
  export_->setToolTip(
      tr("Write the sweep as gaitstudio-cli sweep does: sweep.csv, sweep.json, "
         "one result file per speed, and the chart as PNG and SVG"));
  auto* close = new QPushButton(tr("Close"), this);
  close->setObjectName("closeSweep");
  close->setToolTip(
      tr("Hide the dialog (a sweep in progress goes on; Run ▸ Velocity sweep… "
         "shows it again)"));
  buttons->addWidget(run_);
  buttons->addWidget(cancel_);
  buttons->addStretch(1);
  buttons->addWidget(export_);
  buttons->addWidget(close);
  connect(close, &QPushButton::clicked, this, &QDialog::close);
  connect(export_, &QPushButton::clicked, this, [this] {
    QSettings settings;
    const QString start = settings.value("exportFolder", doc_->studyDir()).toString();
    const QString dir = QFileDialog::getExistingDirectory(this, tr("Export the sweep into"), start);
    if (dir.isEmpty()) return;
    settings.setValue("exportFolder", dir);
    exportTo(dir);
  });
  layout->addLayout(buttons);
  bar_ = new QProgressBar(this);
  layout->addWidget(bar_);
  status_ = new QLabel(this);
  status_->setWordWrap(true);
  layout->addWidget(status_);
  chart_area_ = new QVBoxLayout;
  layout->addLayout(chart_area_, 2);
  table_ = new QTableWidget(0, 6, this);
  table_->setHorizontalHeaderLabels({tr("speed (m/s)"), tr("status"), tr("J_Γ"), tr("d (m)"),
                                     tr("max violation"), tr("what limits it")});
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->horizontalHeaderItem(5)->setToolTip(
      tr("The first of the speed's limits: its most violated constraint group, or, when none is "
         "violated, its first binding one (open the speed for all of them)"));
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setToolTip(tr("Double-click a speed to open its gait"));
  layout->addWidget(table_, 1);
  connect(table_, &QTableWidget::cellDoubleClicked, this,
          [this](int row, int) { openGridPoint(row); });
  connect(run_, &QPushButton::clicked, this, [this] { start(); });
  connect(cancel_, &QPushButton::clicked, this, &SweepDialog::cancel);
  connect(runner_, &EngineRunner::sweepProgress, this, &SweepDialog::onTick);
  connect(runner_, &EngineRunner::sweepFinished, this, &SweepDialog::onFinished);
  connect(runner_, &EngineRunner::idle, this, &SweepDialog::updateButtons);
  updateButtons();
}

void SweepDialog::setRange(double from_mps, double to_mps, double step_mps) {
  from_->setValue(from_mps);
  to_->setValue(to_mps);
  step_->setValue(step_mps);
}

void SweepDialog::clearResults() {
  outcome_ = {};
  updateButtons();
  table_->setRowCount(0);
  bar_->setValue(0);
  status_->clear();
  if (chart_) {
    chart_area_->removeWidget(chart_);
    chart_->deleteLater();
    chart_ = nullptr;
  }
}

void SweepDialog::updateButtons() {
  run_->setEnabled(!runner_->isRunning());
  export_->setEnabled(outcome_.result && outcome_.prepared && !mine_);
  cancel_->setEnabled(runner_->isRunning() && mine_);
}

bool SweepDialog::start() {
  if (runner_->isRunning()) {
    status_->setText(tr("Another run is in progress."));
    return false;
  }
  SweepSettings s;
  try {
    s.speeds_mps = parseSpeedRange(QStringLiteral("%1:%2:%3")
                                       .arg(from_->value(), 0, 'g', 10)
                                       .arg(to_->value(), 0, 'g', 10)
                                       .arg(step_->value(), 0, 'g', 10)
                                       .toStdString());
  } catch (const std::exception& e) {
    status_->setText(QString::fromStdString(e.what()));
    return false;
  }
  s.jobs = jobs_->value();
  s.refine_steps = refine_->value();
  table_->setRowCount(0);
  outcome_ = {};
  study_path_ = doc_->path();
  bar_->setRange(0, static_cast<int>(s.speeds_mps.size()));
  bar_->setValue(0);
  if (!runner_->startSweep(doc_->study(), doc_->studyDir(), s, QFileInfo(doc_->path()).fileName()))
    return false;
  mine_ = true;
  status_->setText(tr("Solving %1 speeds on %2 threads…").arg(s.speeds_mps.size()).arg(s.jobs));
  updateButtons();
  return true;
}

void SweepDialog::cancel() {
  if (mine_ && runner_->isRunning()) {
    runner_->cancel();
    status_->setText(tr("Cancelling…"));
  }
}

void SweepDialog::onTick(const SweepTick& t) {
  if (!mine_) return;
  if (t.phase == "grid") bar_->setValue(std::min(bar_->maximum(), bar_->value() + 1));
  status_->setText(tr("%1 solves done; last: %2 m/s (%3) %4, J_Γ %5")
                       .arg(t.solves_done)
                       .arg(t.speed_mps, 0, 'f', 4)
                       .arg(t.phase)
                       .arg(t.feasible ? tr("feasible") : tr("infeasible"))
                       .arg(t.cost_J, 0, 'g', 6));
}

void SweepDialog::onFinished(const SweepOutcome& o) {
  if (!mine_) return;
  mine_ = false;
  updateButtons();
  showSweep(o, {});
  Q_EMIT sweepFinished();
}

bool SweepDialog::openFile(const QString& path) {
  if (runner_->isRunning() && mine_) return false;
  SweepOutcome o;
  std::string opened_study;
  try {
    OpenedSweep opened = openSweepFile(path.toStdString());
    opened_study = opened.study_path;
    o.prepared = opened.prepared;
    o.result = std::make_shared<SweepResult>(std::move(opened.result));
    if (o.prepared) {
      Study basis = o.prepared->study();
      basis.problem.imposed_speed_mps = 0.0;  // as for a sweep run here
      o.basis_json = studyToJson(basis);
    }
    o.source =
        tr("sweep file %1").arg(QDir::toNativeSeparators(QFileInfo(path).absoluteFilePath()));
  } catch (const std::exception& e) {
    status_->setText(tr("Cannot open %1: %2").arg(path, QString::fromStdString(e.what())));
    throw;
  }
  study_path_ = QString::fromStdString(opened_study);
  showSweep(o, tr("From %1. ").arg(QDir::toNativeSeparators(path)));
  return true;
}

QStringList SweepDialog::exportTo(const QString& dir) {
  if (!outcome_.result || !outcome_.prepared) {
    status_->setText(tr("Nothing to export yet: run a sweep first."));
    return {};
  }
  try {
    const std::string d = dir.toStdString();
    std::vector<std::pair<std::string, std::string>> files;
    for (auto& [name, text] : sweepFiles(*outcome_.prepared, *outcome_.result,
                                         study_path_.toStdString(), jobs_->value()))
      files.push_back(
          {QDir(dir).filePath(QString::fromStdString(name)).toStdString(), std::move(text)});
    for (auto& f : renderSweepPlots(*outcome_.result, d)) files.push_back(std::move(f));
    QDir().mkpath(dir);
    writeFilesAtomically(files);
    QStringList written;
    for (const auto& f : files) written << QString::fromStdString(f.first);
    status_->setText(
        tr("Wrote %1 files into %2.").arg(written.size()).arg(QDir::toNativeSeparators(dir)));
    return written;
  } catch (const std::exception& e) {
    status_->setText(tr("Cannot export the sweep: %1").arg(QString::fromStdString(e.what())));
    return {};
  }
}

void SweepDialog::showSweep(const SweepOutcome& o, const QString& prefix) {
  outcome_ = o;
  updateButtons();
  if (!o.result) {
    status_->setText(tr("The sweep could not run: %1").arg(o.error));
    return;
  }
  const SweepResult& r = *o.result;
  bar_->setValue(bar_->maximum());
  // What limits each point most: the first line of its limits (engine/optim/limits.hpp).
  // (limitsOfSolve: the list the speed's gait shows when opened, and its result file).
  auto topLimit = [&](const SweepPoint& p) {
    if (!o.prepared) return QString();
    try {
      const std::vector<LimitingGroup> g =
          limitsOfSolve(*o.prepared->withImposedSpeed(p.speed_mps), p.result);
      return g.empty() ? QString() : QString::fromStdString(describeLimit(g.front()));
    } catch (const std::exception& e) {  // the table still shows the point
      return tr("(cannot tell: %1)").arg(QString::fromUtf8(e.what()));
    }
  };
  table_->setRowCount(static_cast<int>(r.points.size()));
  for (int i = 0; i < static_cast<int>(r.points.size()); ++i) {
    const SweepPoint& p = r.points[static_cast<std::size_t>(i)];
    const GaitEvaluation& ev = p.result.evaluation;
    const QStringList cells = {QString::number(p.speed_mps, 'f', 4),
                               QString::fromLatin1(toString(p.result.status)),
                               QString::number(ev.cost_J, 'g', 7),
                               QString::number(ev.step.half_step_length_m, 'f', 4),
                               QString::number(ev.maxViolation(), 'e', 2),
                               topLimit(p)};
    for (int c = 0; c < cells.size(); ++c) {
      auto* item = new QTableWidgetItem(cells[c]);
      if (!p.feasible) item->setForeground(QColor(160, 0, 0));
      table_->setItem(i, c, item);
    }
  }
  QString text = prefix + (r.cancelled ? tr("Cancelled. ") : QString());
  text += std::isfinite(r.largest_feasible_speed_mps)
              ? tr("Largest feasible speed %1 m/s").arg(r.largest_feasible_speed_mps, 0, 'f', 4)
              : tr("No feasible speed found");
  if (std::isfinite(r.smallest_infeasible_speed_mps)) {
    text += tr(" (none found at %1 m/s)").arg(r.smallest_infeasible_speed_mps, 0, 'f', 4);
    for (const std::vector<SweepPoint>* list : {&r.refinement, &r.points}) {
      const auto at = std::find_if(list->begin(), list->end(), [&](const SweepPoint& p) {
        return !p.feasible && p.speed_mps == r.smallest_infeasible_speed_mps;
      });
      if (at == list->end()) continue;
      if (const QString top = topLimit(*at); !top.isEmpty()) text += tr(", where %1").arg(top);
      break;
    }
  } else if (std::isfinite(r.largest_feasible_speed_mps)) {
    text += tr(" (the top of the grid: it may be higher)");
  }
  text += tr("; %1 solves, %2 s. Double-click a speed to open its gait.")
              .arg(r.solves)
              .arg(r.wall_time_s, 0, 'f', 1);
  status_->setText(text);
  // J against speed (Fig. 8); clicking a point opens its gait.
  auto* chart = new SweepChart(r);
  connect(chart, &SweepChart::pointClicked, this, [this](int index) { openPoint(index); });
  auto* view = new QChartView(chart, this);
  view->setObjectName("sweepChartView");
  view->setRenderHint(QPainter::Antialiasing);
  view->setMinimumHeight(260);
  if (chart_) {
    chart_area_->removeWidget(chart_);
    chart_->deleteLater();
  }
  chart_ = view;
  chart_area_->addWidget(view);
}

bool SweepDialog::openGridPoint(int index) {
  if (!outcome_.result || index < 0 || index >= static_cast<int>(outcome_.result->points.size()))
    return false;
  return openPoint(index);
}

bool SweepDialog::openPoint(int index) {
  if (!outcome_.result || !outcome_.prepared) return false;  // a file with no evaluated point
  const SweepPoint* pp = nullptr;
  try {
    pp = &SweepChart::pointAt(*outcome_.result, index);
  } catch (const std::out_of_range&) {
    return false;
  }
  const SweepPoint& p = *pp;
  SolveOutcome o;
  try {  // called from clicks: nothing may escape into Qt's event loop
    o.prepared = outcome_.prepared->withImposedSpeed(p.speed_mps);
    o.result = std::make_shared<SolveResult>(p.result);
    o.view = GaitViewData::from(*o.prepared, *o.result);
    o.basis_json = outcome_.basis_json;
    o.sweep_point = true;
    o.source = tr("sweep point %1 m/s of the %2").arg(p.speed_mps, 0, 'f', 4).arg(outcome_.source);
  } catch (const std::exception& e) {
    status_->setText(tr("Cannot open %1 m/s: %2")
                         .arg(p.speed_mps, 0, 'f', 4)
                         .arg(QString::fromStdString(e.what())));
    return false;
  }
  Q_EMIT pointOpened(o);
  return true;
}

}  // namespace gs::ui
