#pragma once
// File ▸ Export ▸ Robot trajectory…: the rate, the steps and the angle unit of the
// robot-ready export (engine/run/trajectory_export.hpp), remembered between sessions
// (QSettings "trajectoryExport/*"). Says so when the shown result is stale.

#include <QDialog>

#include "run/trajectory_export.hpp"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QSpinBox;

namespace gs::ui {

class TrajectoryExportDialog : public QDialog {
  Q_OBJECT
 public:
  /// `step_duration_s`: T_s of the shown gait (for the row count); `stale`: the shown result
  /// no longer answers the study in the editor.
  TrajectoryExportDialog(double step_duration_s, bool stale, QWidget* parent = nullptr);

  TrajectoryExportOptions options() const;
  void setOptions(const TrajectoryExportOptions& options);
  /// Stores the chosen options as the next dialog's defaults.
  void remember() const;
  /// "2 steps = 1.16 s at 500 Hz: 581 rows", or why the options are refused.
  QLabel* summaryLabel() const { return summary_; }
  QLabel* staleLabel() const { return stale_; }

 private:
  void updateSummary();

  double step_duration_s_;
  QDoubleSpinBox* rate_;
  QSpinBox* steps_;
  QComboBox* unit_;
  QLabel* summary_;
  QLabel* stale_;
  class QPushButton* ok_;
};

}  // namespace gs::ui
