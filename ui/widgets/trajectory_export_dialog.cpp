#include "ui/widgets/trajectory_export_dialog.hpp"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QPushButton>
#include <QSettings>
#include <QSpinBox>
#include <QVBoxLayout>

#include <stdexcept>

namespace gs::ui {

TrajectoryExportDialog::TrajectoryExportDialog(double step_duration_s, bool stale, QWidget* parent)
    : QDialog(parent), step_duration_s_(step_duration_s) {
  setWindowTitle(tr("Export robot trajectory"));
  auto* layout = new QVBoxLayout(this);
  auto* intro = new QLabel(
      tr("The gait walked over N steps (footfalls) with the leg exchange applied, in "
         "continuous time and in the world frame of the first stance sole, resampled from its "
         "splines: one column per URDF joint, the trunk link's pose and the centre of mass. "
         "docs/file-formats.md has every column."),
      this);
  intro->setWordWrap(true);
  layout->addWidget(intro);
  auto* form = new QFormLayout;
  rate_ = new QDoubleSpinBox(this);
  rate_->setObjectName("exportRate");
  rate_->setRange(1.0, 100000.0);
  rate_->setDecimals(1);
  rate_->setSuffix(tr(" Hz"));
  rate_->setToolTip(tr("Samples per second, e.g. 100, 500 or 1000 Hz"));
  form->addRow(tr("Rate"), rate_);
  steps_ = new QSpinBox(this);
  steps_->setObjectName("exportSteps");
  steps_->setRange(1, 1000);
  steps_->setToolTip(tr("Footfalls (the paper's half steps); 2 steps are one period"));
  form->addRow(tr("Steps"), steps_);
  unit_ = new QComboBox(this);
  unit_->setObjectName("exportUnit");
  unit_->addItem(tr("rad and rad/s"));
  unit_->addItem(tr("deg and deg/s"));
  form->addRow(tr("Angles"), unit_);
  layout->addLayout(form);
  summary_ = new QLabel(this);
  summary_->setObjectName("exportSummary");
  summary_->setWordWrap(true);
  layout->addWidget(summary_);
  stale_ = new QLabel(tr("⚠ The shown result is stale: this exports the gait solved before "
                         "your edits, not the study in the editor."),
                      this);
  stale_->setObjectName("exportStale");
  stale_->setWordWrap(true);
  stale_->setStyleSheet("color: #b35900;");
  stale_->setVisible(stale);
  layout->addWidget(stale_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  ok_ = buttons->button(QDialogButtonBox::Ok);
  ok_->setText(tr("Export…"));
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  layout->addWidget(buttons);

  QSettings settings;
  TrajectoryExportOptions o;
  o.rate_Hz = settings.value("trajectoryExport/rate_Hz", o.rate_Hz).toDouble();
  o.steps = settings.value("trajectoryExport/steps", o.steps).toInt();
  o.degrees = settings.value("trajectoryExport/degrees", false).toBool();
  setOptions(o);
  connect(rate_, &QDoubleSpinBox::valueChanged, this, &TrajectoryExportDialog::updateSummary);
  connect(steps_, &QSpinBox::valueChanged, this, &TrajectoryExportDialog::updateSummary);
  updateSummary();
}

TrajectoryExportOptions TrajectoryExportDialog::options() const {
  return {rate_->value(), steps_->value(), unit_->currentIndex() == 1};
}

void TrajectoryExportDialog::setOptions(const TrajectoryExportOptions& o) {
  rate_->setValue(o.rate_Hz);
  steps_->setValue(o.steps);
  unit_->setCurrentIndex(o.degrees ? 1 : 0);
  updateSummary();
}

void TrajectoryExportDialog::remember() const {
  const TrajectoryExportOptions o = options();
  QSettings settings;
  settings.setValue("trajectoryExport/rate_Hz", o.rate_Hz);
  settings.setValue("trajectoryExport/steps", o.steps);
  settings.setValue("trajectoryExport/degrees", o.degrees);
}

void TrajectoryExportDialog::updateSummary() {
  const TrajectoryExportOptions o = options();
  try {
    checkTrajectoryExportOptions(o, step_duration_s_);
    const double duration_s = o.steps * step_duration_s_;
    const long long rows = trajectorySampleCount(o, step_duration_s_);
    summary_->setText((o.steps == 1 ? tr("1 step of %2 s = %3 s at %4 Hz: %5 rows")
                                    : tr("%1 steps of %2 s = %3 s at %4 Hz: %5 rows").arg(o.steps))
                          .arg(step_duration_s_, 0, 'g', 4)
                          .arg(duration_s, 0, 'g', 5)
                          .arg(o.rate_Hz, 0, 'g', 6)
                          .arg(rows));
    summary_->setStyleSheet(QString());
    ok_->setEnabled(true);
  } catch (const std::invalid_argument& e) {
    summary_->setText(QString::fromStdString(e.what()));
    summary_->setStyleSheet("color: #b00020;");
    ok_->setEnabled(false);
  }
}

}  // namespace gs::ui
