#pragma once
// Run ▸ Design study… (issue #16, part 5): one or two of the study's settings over a grid
// (run/design_map.hpp), solved in the background with live fill and cancel. The map is drawn
// by MapChart (ui/charts/map_chart.hpp): a heat map for two settings, a line chart for one,
// coloured by the chosen metric (J, largest feasible speed, energy per metre, cost of
// transport, peak torque fraction, …) with a colour bar; infeasible cells hatched, points that
// could not be posed cross-hatched, the feasibility boundary drawn. A second tab shows the
// same points as a grid of numbers. Hovering a cell shows its figures, clicking it opens its
// gait in the main window (labelled as that map point). Export writes map.csv and map.json as
// `gaitstudio-cli map` does, and the chart as PNG and SVG.

#include <QDialog>

#include <memory>
#include <optional>
#include <vector>

#include "ui/widgets/engine_runner.hpp"

class QCheckBox;
class QComboBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTableWidget;
class QTabWidget;
class QTimer;

namespace gs::ui {

class MapChart;
class StudyDocument;

class DesignStudyDialog : public QDialog {
  Q_OBJECT
 public:
  DesignStudyDialog(StudyDocument* doc, EngineRunner* runner, QWidget* parent = nullptr);

  /// What a cell can show.
  enum class Metric {
    Cost,
    LargestSpeed,
    WorkPerMetre,
    ElectricalPerMetre,
    CostOfTransport,
    PeakTorqueFraction,
    HalfStep
  };
  /// The map's settings: `first` and optional `second` as KEY=FROM:TO:STEP (the CLI's --vary).
  void setAxes(const QString& first, const QString& second = {});
  void setMaxSpeed(bool on, const QString& grid = {});
  void setMetric(Metric m);
  void setJobs(int jobs);
  /// Starts the map (false, the status line says why, on bad settings or another run).
  bool start();
  void cancel();
  /// Forgets the map (another study was opened). Only while no map of this dialog runs.
  void clearResults();
  /// Shows a map written by `gaitstudio-cli map` or `merge` (map.json) as if it had run here:
  /// its settings, the chart and grid, points to open (run/map_file.hpp). Throws
  /// std::invalid_argument naming the file and what is wrong (the dialog keeps what it
  /// showed); false while a map of this dialog runs.
  bool openFile(const QString& path);
  /// Writes map.csv and map.json into `dir`, all or nothing; the files written.
  QStringList exportTo(const QString& dir);
  /// Opens point `index`'s gait in the main window (pointOpened); false while the map runs or
  /// for a point without a gait.
  bool openPoint(int index);

  const MapOutcome* outcome() const { return outcome_.result ? &outcome_ : nullptr; }
  QTableWidget* grid() const { return grid_; }
  /// The heat map (a line chart for one setting): the same points and metric as the grid.
  MapChart* chart() const { return chart_; }
  /// The chart's metric name (ui/charts/map_chart.hpp) of the shown metric.
  std::string metricName() const;
  QLabel* statusLabel() const { return status_; }
  QLabel* legendLabel() const { return legend_; }
  /// The grid cell (row, column) of point `index`.
  std::pair<int, int> cellOf(int index) const;
  /// Points reported so far (solved or refused) in the map shown; the cells follow within a
  /// tenth of a second (repaints are coalesced).
  int reportedPoints() const;
  /// The shown value of point `index` for the current metric (NaN when it has none).
  double valueOf(int index) const;

 Q_SIGNALS:
  void pointOpened(const gs::ui::SolveOutcome& outcome);
  void mapFinished();

 private:
  struct PointState {
    bool reported = false;
    bool feasible = false;
    QString status, error;
    double cost_J = std::numeric_limits<double>::quiet_NaN();
    double half_step_m = std::numeric_limits<double>::quiet_NaN();
    double largest_speed_mps = std::numeric_limits<double>::quiet_NaN();
    std::optional<MapPointFigures> figures;
  };
  void onTick(const MapTick& tick);
  void onFinished(const MapOutcome& outcome);
  /// Shows a finished map (run here or read from a file): every point's final figures.
  void showMap(const MapOutcome& outcome, const QString& prefix);
  void buildGrid();
  void repaintGrid();
  void updateButtons();
  void suggestRange(QComboBox* key, QLineEdit* range);
  void refreshKeys();
  double metricOf(const PointState& p) const;
  bool feasibleFor(const PointState& p) const;
  QString tooltipOf(int index) const;

  StudyDocument* doc_;
  EngineRunner* runner_;
  QComboBox* key1_ = nullptr;
  QLineEdit* range1_ = nullptr;
  QCheckBox* two_ = nullptr;
  QComboBox* key2_ = nullptr;
  QLineEdit* range2_ = nullptr;
  QComboBox* metric_ = nullptr;
  QCheckBox* max_speed_ = nullptr;
  QLineEdit* speed_grid_ = nullptr;
  QSpinBox* jobs_ = nullptr;
  QPushButton* run_ = nullptr;
  QPushButton* cancel_ = nullptr;
  QPushButton* export_ = nullptr;
  QProgressBar* bar_ = nullptr;
  QLabel* status_ = nullptr;
  QLabel* legend_ = nullptr;
  QLabel* axes_label_ = nullptr;
  QTableWidget* grid_ = nullptr;
  MapChart* chart_ = nullptr;
  QTabWidget* views_ = nullptr;
  QTimer* repaint_ = nullptr;  ///< coalesces the live ticks' repaints
  std::vector<MapAxis> axes_;  ///< of the map shown
  std::vector<PointState> points_;
  MapOutcome outcome_;
  bool mine_ = false;
};

}  // namespace gs::ui
