#pragma once
// Velocity sweep (the paper's Fig. 8): a speed range and step, run in the background with
// per-speed progress and cancel, then J against the imposed speed; choosing a point opens
// that speed's gait in the main window.

#include <QDialog>

#include <memory>

#include "ui/widgets/engine_runner.hpp"

class QDoubleSpinBox;
class QSpinBox;
class QPushButton;
class QProgressBar;
class QLabel;
class QTableWidget;
class QVBoxLayout;

namespace gs::ui {

class StudyDocument;

class SweepDialog : public QDialog {
  Q_OBJECT
 public:
  SweepDialog(StudyDocument* doc, EngineRunner* runner, QWidget* parent = nullptr);

  bool start();
  void cancel();
  void setRange(double from_mps, double to_mps, double step_mps);
  /// Forgets the last sweep (table, chart, outcome): another study was opened, and its
  /// points are not that study's. Call only while no sweep of this dialog runs.
  void clearResults();
  const SweepOutcome* outcome() const { return outcome_.result ? &outcome_ : nullptr; }
  /// Shows a sweep written by `gaitstudio-cli sweep` (sweep.json and its result files) as
  /// if it had run here: table, chart, status, points to open. Throws std::invalid_argument
  /// naming the file and what is wrong (the dialog keeps what it showed); false while a
  /// sweep of this dialog runs.
  bool openFile(const QString& path);
  /// Writes the shown sweep into `dir` as `gaitstudio-cli sweep` does (sweep.csv,
  /// sweep.json, one result file per evaluated point) plus the chart (plot-sweep.png, .svg),
  /// all or nothing; returns the files written, empty (the status line says why) if there is
  /// no sweep or a write failed.
  QStringList exportTo(const QString& dir);
  /// Opens the kept solve of grid point `index` (emits openPoint); false if out of range.
  bool openGridPoint(int index);
  /// Opens point `index` of SweepChart's numbering (grid, then refinement).
  bool openPoint(int index);
  /// The J-against-speed chart of the last sweep (null before one ends).
  QWidget* chartView() const { return chart_; }
  QTableWidget* table() const { return table_; }
  QLabel* statusLabel() const { return status_; }

 Q_SIGNALS:
  void pointOpened(const gs::ui::SolveOutcome& outcome);
  void sweepFinished();

 private:
  void onTick(const SweepTick& tick);
  void onFinished(const SweepOutcome& outcome);
  /// Table, chart and status of `outcome` (`prefix` starts the status line).
  void showSweep(const SweepOutcome& outcome, const QString& prefix);
  void updateButtons();

  StudyDocument* doc_;
  EngineRunner* runner_;
  QDoubleSpinBox* from_ = nullptr;
  QDoubleSpinBox* to_ = nullptr;
  QDoubleSpinBox* step_ = nullptr;
  QSpinBox* jobs_ = nullptr;
  QSpinBox* refine_ = nullptr;
  QPushButton* run_ = nullptr;
  QPushButton* cancel_ = nullptr;
  QPushButton* export_ = nullptr;
  QProgressBar* bar_ = nullptr;
  QLabel* status_ = nullptr;
  QTableWidget* table_ = nullptr;
  QVBoxLayout* chart_area_ = nullptr;
  QWidget* chart_ = nullptr;
  SweepOutcome outcome_;
  QString study_path_;  ///< the base study's file, recorded in an exported sweep.json
  bool mine_ = false;   // the runner's current run is this dialog's
};

}  // namespace gs::ui
