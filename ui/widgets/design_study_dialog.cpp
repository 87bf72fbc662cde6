#include "ui/widgets/design_study_dialog.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QFontMetrics>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPainter>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QTabWidget>
#include <QTableWidget>
#include <QThread>
#include <QTimer>
#include <QVBoxLayout>

#include <algorithm>
#include <array>
#include <cmath>

#include <nlohmann/json.hpp>

#include "io/atomic_file.hpp"
#include "io/study.hpp"
#include "run/map_file.hpp"
#include "ui/charts/map_chart.hpp"
#include "ui/widgets/study_document.hpp"

namespace gs::ui {
namespace {

using Metric = DesignStudyDialog::Metric;

struct MetricInfo {
  Metric metric;
  const char* label;  ///< with its unit
  const char* chart;  ///< the chart's (and --metric's) name
};
const std::array<MetricInfo, 7> kMetrics = {{
    {Metric::Cost, "J_Γ (N² m s)", "cost_J_N2ms"},
    {Metric::LargestSpeed, "largest feasible speed (m/s)", "largest_feasible_speed_mps"},
    {Metric::WorkPerMetre, "joint work per metre (J/m)", "positive_work_per_m_J_per_m"},
    {Metric::ElectricalPerMetre, "electrical energy per metre (J/m)",
     "electrical_energy_per_m_J_per_m"},
    {Metric::CostOfTransport, "cost of transport (electrical)", "cost_of_transport"},
    {Metric::PeakTorqueFraction, "peak torque / effort limit, worst joint", "max_torque_fraction"},
    {Metric::HalfStep, "half-step length d (m)", "half_step_length_m"},
}};

QString number(double v) {
  return std::isfinite(v) ? QString::number(v, 'g', 4) : QStringLiteral("—");
}

/// The study's current value of `key` (a joint's limit from the prepared limits), NaN if none.
double currentValue(const PreparedStudy& p, const std::string& key) {
  if (key.rfind("joints.", 0) == 0) {
    const std::string rest = key.substr(7);
    const std::string joint = rest.substr(0, rest.find('.')),
                      field = rest.substr(rest.find('.') + 1);
    int i = 0;
    if (joint != "*") {
      while (i < kChainJoints && p.chain().joints()[static_cast<size_t>(i)].name != joint) ++i;
      if (i == kChainJoints) return std::nan("");
    }
    const JointLimitSet& l = p.limits();
    if (field == "lower_rad") return l.lower_rad[i];
    if (field == "upper_rad") return l.upper_rad[i];
    if (field == "velocity_radps") return l.velocity_radps[i];
    if (field == "effort_Nm") return l.effort_Nm[i];
    if (field == "stall_torque_Nm") return l.stall_torque_Nm[i];
    if (field == "no_load_speed_radps") return l.no_load_speed_radps[i];
    if (field == "gear_ratio") return l.gear_ratio[i];
    if (field == "torque_constant_NmpA") return l.torque_constant_NmpA[i];
    if (field == "winding_resistance_ohm") return l.winding_resistance_ohm[i];
    return std::nan("");
  }
  const nlohmann::json j = nlohmann::json::parse(studyToJson(p.study()));
  std::string pointer = "/" + key;
  std::replace(pointer.begin(), pointer.end(), '.', '/');
  const nlohmann::json::json_pointer ptr(pointer);
  if (!j.contains(ptr) || !j.at(ptr).is_number()) return std::nan("");
  return j.at(ptr).get<double>();
}

}  // namespace

DesignStudyDialog::DesignStudyDialog(StudyDocument* doc, EngineRunner* runner, QWidget* parent)
    : QDialog(parent), doc_(doc), runner_(runner) {
  setObjectName("DesignStudyDialog");
  setWindowTitle(tr("Design study"));
  resize(980, 720);
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  auto axisRow = [this](QComboBox*& key, QLineEdit*& range, const QString& name) {
    auto* row = new QHBoxLayout;
    key = new QComboBox(this);
    key->setObjectName(name + "Key");
    key->setEditable(true);  // every key --list-keys names; typing filters
    key->setMinimumContentsLength(28);
    key->setToolTip(
        tr("A numeric setting of the study by its key in the study file "
           "(joints.*.<limit> sets all twelve joints; docs/design-studies.md)"));
    range = new QLineEdit(this);
    range->setObjectName(name + "Range");
    range->setPlaceholderText(tr("FROM:TO:STEP"));
    range->setToolTip(tr("FROM, FROM + STEP, … up to TO inclusive, in the setting's unit"));
    row->addWidget(key, 3);
    row->addWidget(range, 2);
    connect(key, &QComboBox::currentTextChanged, this,
            [this, key, range] { suggestRange(key, range); });
    return row;
  };
  form->addRow(tr("Setting"), axisRow(key1_, range1_, "first"));
  two_ = new QCheckBox(tr("and a second setting"), this);
  two_->setObjectName("secondAxis");
  form->addRow(two_, axisRow(key2_, range2_, "second"));
  metric_ = new QComboBox(this);
  metric_->setObjectName("metric");
  for (const MetricInfo& m : kMetrics) metric_->addItem(tr(m.label), static_cast<int>(m.metric));
  form->addRow(tr("Show"), metric_);
  auto* speed_row = new QHBoxLayout;
  max_speed_ = new QCheckBox(tr("the largest feasible speed at each point, over"), this);
  max_speed_->setObjectName("maxSpeed");
  speed_grid_ = new QLineEdit(QStringLiteral("0.05:0.6:0.05"), this);
  speed_grid_->setObjectName("speedGrid");
  speed_grid_->setToolTip(
      tr("The imposed speeds (m/s) each point is swept over, then refined "
         "past the largest feasible one"));
  speed_row->addWidget(max_speed_);
  speed_row->addWidget(speed_grid_, 1);
  speed_row->addWidget(new QLabel(tr("m/s"), this));
  form->addRow(tr("Also"), speed_row);
  jobs_ = new QSpinBox(this);
  jobs_->setObjectName("jobs");
  jobs_->setRange(1, 256);
  jobs_->setValue(std::max(1, QThread::idealThreadCount()));
  form->addRow(tr("Threads"), jobs_);
  layout->addLayout(form);

  auto* buttons = new QHBoxLayout;
  run_ = new QPushButton(tr("Run map"), this);
  run_->setObjectName("runMap");
  cancel_ = new QPushButton(tr("Cancel"), this);
  cancel_->setObjectName("cancelMap");
  export_ = new QPushButton(tr("Export…"), this);
  export_->setObjectName("exportMap");
  export_->setToolTip(
      tr("Write map.csv and map.json as gaitstudio-cli map does, and the "
         "shown chart as PNG and SVG (map-METRIC.png, .svg)"));
  auto* close = new QPushButton(tr("Close"), this);
  close->setToolTip(tr("Hide the dialog (a map in progress goes on)"));
  buttons->addWidget(run_);
  buttons->addWidget(cancel_);
  buttons->addStretch(1);
  buttons->addWidget(export_);
  buttons->addWidget(close);
  layout->addLayout(buttons);
  bar_ = new QProgressBar(this);
  layout->addWidget(bar_);
  status_ = new QLabel(this);
  status_->setObjectName("mapStatus");
  status_->setWordWrap(true);
  layout->addWidget(status_);
  legend_ = new QLabel(this);
  legend_->setObjectName("mapLegend");
  axes_label_ = new QLabel(this);
  axes_label_->setObjectName("mapAxes");
  views_ = new QTabWidget(this);
  views_->setObjectName("mapViews");
  chart_ = new MapChart(this);
  chart_->setObjectName("mapChart");
  views_->addTab(chart_, tr("Map"));
  grid_ = new QTableWidget(0, 0, this);
  grid_->setObjectName("mapGrid");
  grid_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  grid_->setSelectionMode(QAbstractItemView::SingleSelection);
  grid_->setMouseTracking(true);
  grid_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  grid_->verticalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  // The numbers: the grid with its own colour key and axis names (the chart has both).
  auto* numbers = new QWidget(this);
  auto* numbers_layout = new QVBoxLayout(numbers);
  numbers_layout->setContentsMargins(0, 4, 0, 0);
  numbers_layout->addWidget(legend_);
  numbers_layout->addWidget(axes_label_);
  numbers_layout->addWidget(grid_, 1);
  views_->addTab(numbers, tr("Numbers"));
  layout->addWidget(views_, 1);
  connect(chart_, &MapChart::pointClicked, this, [this](int index) { openPoint(index); });
  repaint_ = new QTimer(this);
  repaint_->setSingleShot(true);
  repaint_->setInterval(100);
  connect(repaint_, &QTimer::timeout, this, [this] { repaintGrid(); });

  connect(close, &QPushButton::clicked, this, &QDialog::close);
  connect(run_, &QPushButton::clicked, this, [this] { start(); });
  connect(cancel_, &QPushButton::clicked, this, &DesignStudyDialog::cancel);
  connect(export_, &QPushButton::clicked, this, [this] {
    QSettings settings;
    const QString from = settings.value("exportFolder", doc_->studyDir()).toString();
    const QString dir = QFileDialog::getExistingDirectory(this, tr("Export the map into"), from);
    if (dir.isEmpty()) return;
    settings.setValue("exportFolder", dir);
    exportTo(dir);
  });
  connect(metric_, &QComboBox::currentIndexChanged, this, [this] { repaintGrid(); });
  connect(two_, &QCheckBox::toggled, this, [this](bool on) {
    key2_->setEnabled(on);
    range2_->setEnabled(on);
  });
  connect(grid_, &QTableWidget::cellClicked, this, [this](int row, int column) {
    if (axes_.empty()) return;
    const int n0 = static_cast<int>(axes_[0].values.size());
    const int rows = axes_.size() > 1 ? static_cast<int>(axes_[1].values.size()) : 1;
    openPoint(column + (rows - 1 - row) * n0);
  });
  connect(runner_, &EngineRunner::mapProgress, this, &DesignStudyDialog::onTick);
  connect(runner_, &EngineRunner::mapFinished, this, &DesignStudyDialog::onFinished);
  connect(runner_, &EngineRunner::idle, this, &DesignStudyDialog::updateButtons);

  refreshKeys();
  // Sole length x every joint's speed, until the user picks others.
  key1_->setCurrentText(QStringLiteral("contact.sole_length_m"));
  key2_->setCurrentText(QStringLiteral("joints.*.velocity_radps"));
  two_->setChecked(true);
  updateButtons();
}

void DesignStudyDialog::refreshKeys() {
  // The study's keys (gaitstudio-cli map --list-keys); what was typed or picked stays.
  QStringList keys;
  try {
    for (const std::string& k : mapKeys(doc_->prepared())) keys << QString::fromStdString(k);
  } catch (const std::exception&) {  // no study prepared yet: typed keys still work
  }
  for (QComboBox* box : {key1_, key2_}) {
    const QString text = box->currentText();
    const QSignalBlocker quiet(box);
    box->clear();
    box->addItems(keys);
    box->setCurrentText(text);
  }
}

void DesignStudyDialog::suggestRange(QComboBox* key, QLineEdit* range) {
  double v = std::nan("");
  try {
    v = currentValue(doc_->prepared(), key->currentText().toStdString());
  } catch (const std::exception&) {
  }
  const std::string k = key->currentText().toStdString();
  if (k == "speed.imposed_mps" && !(v > 0)) {
    range->setText(QStringLiteral("0.1:0.4:0.05"));
    return;
  }
  if (!std::isfinite(v)) return;
  if (k == "timing.segments" || k == "timing.samples") {
    range->setText(QStringLiteral("%1:%2:1").arg(std::max(1.0, v - 1)).arg(v + 1));
    return;
  }
  if (v == 0) {  // a payload of 0 kg, a gap of 0 m
    range->setText(QStringLiteral("0:1:0.25"));
    return;
  }
  // ±20 % in five steps, on round numbers.
  const double step = std::abs(v) * 0.1;
  const double mag = std::pow(10.0, std::floor(std::log10(step)));
  const double s = std::round(step / mag) * mag;
  const double from = std::round((v - 2 * s) / s) * s, to = std::round((v + 2 * s) / s) * s;
  range->setText(
      QStringLiteral("%1:%2:%3").arg(from, 0, 'g', 6).arg(to, 0, 'g', 6).arg(s, 0, 'g', 6));
}

void DesignStudyDialog::setAxes(const QString& first, const QString& second) {
  auto put = [](const QString& text, QComboBox* key, QLineEdit* range) {
    const int eq = static_cast<int>(text.indexOf('='));
    key->setCurrentText(text.left(eq));
    range->setText(text.mid(eq + 1));
  };
  put(first, key1_, range1_);
  two_->setChecked(!second.isEmpty());
  if (!second.isEmpty()) put(second, key2_, range2_);
}

void DesignStudyDialog::setMaxSpeed(bool on, const QString& grid) {
  max_speed_->setChecked(on);
  if (!grid.isEmpty()) speed_grid_->setText(grid);
}

void DesignStudyDialog::setMetric(Metric m) {
  metric_->setCurrentIndex(metric_->findData(static_cast<int>(m)));
}

void DesignStudyDialog::setJobs(int jobs) {
  jobs_->setValue(jobs);
}

void DesignStudyDialog::updateButtons() {
  run_->setEnabled(!runner_->isRunning());
  cancel_->setEnabled(runner_->isRunning() && mine_);
  export_->setEnabled(outcome_.result && outcome_.prepared && !mine_);
}

void DesignStudyDialog::clearResults() {
  refreshKeys();  // another study or model: its own keys (payloads, joints)
  outcome_ = {};
  axes_.clear();
  points_.clear();
  grid_->clear();
  grid_->setRowCount(0);
  grid_->setColumnCount(0);
  legend_->clear();
  axes_label_->clear();
  status_->clear();
  bar_->setValue(0);
  updateButtons();
}

bool DesignStudyDialog::start() {
  if (runner_->isRunning()) {
    status_->setText(tr("Another run is in progress."));
    return false;
  }
  MapSettings s;
  try {
    s.axes.push_back(parseMapAxis((key1_->currentText() + '=' + range1_->text()).toStdString()));
    if (two_->isChecked())
      s.axes.push_back(parseMapAxis((key2_->currentText() + '=' + range2_->text()).toStdString()));
    s.jobs = jobs_->value();
    s.max_speed = max_speed_->isChecked();
    if (s.max_speed) s.speed_sweep.speeds_mps = parseSpeedRange(speed_grid_->text().toStdString());
    checkMapSettings(doc_->prepared(), s);  // the CLI's words, before anything runs
  } catch (const std::exception& e) {
    status_->setText(tr("Cannot run the map: %1").arg(QString::fromStdString(e.what())));
    return false;
  }
  clearResults();
  axes_ = s.axes;
  buildGrid();
  bar_->setRange(0, static_cast<int>(points_.size()));
  if (!runner_->startMap(doc_->study(), doc_->studyDir(), s, QFileInfo(doc_->path()).fileName(),
                         doc_->path()))
    return false;
  mine_ = true;
  status_->setText(tr("Solving %1 points on %2 threads…").arg(points_.size()).arg(s.jobs));
  updateButtons();
  return true;
}

void DesignStudyDialog::cancel() {
  if (mine_ && runner_->isRunning()) {
    runner_->cancel();
    status_->setText(tr("Cancelling…"));
  }
}

std::string DesignStudyDialog::metricName() const {
  const auto m = static_cast<Metric>(metric_->currentData().toInt());
  for (const MetricInfo& i : kMetrics)
    if (i.metric == m) return i.chart;
  return "cost_J_N2ms";
}

std::pair<int, int> DesignStudyDialog::cellOf(int index) const {
  const int n0 = static_cast<int>(axes_.at(0).values.size());
  const int rows = axes_.size() > 1 ? static_cast<int>(axes_[1].values.size()) : 1;
  return {rows - 1 - index / n0, index % n0};  // the second axis grows upwards
}

void DesignStudyDialog::buildGrid() {
  const int n0 = static_cast<int>(axes_[0].values.size());
  const int n1 = axes_.size() > 1 ? static_cast<int>(axes_[1].values.size()) : 1;
  points_.assign(static_cast<size_t>(n0 * n1), PointState{});
  grid_->clear();
  grid_->setColumnCount(n0);
  grid_->setRowCount(n1);
  QStringList columns, rows;
  for (double v : axes_[0].values) columns << number(v);
  for (int r = n1 - 1; r >= 0; --r)
    rows << (axes_.size() > 1 ? number(axes_[1].values[static_cast<size_t>(r)]) : QString());
  grid_->setHorizontalHeaderLabels(columns);
  grid_->setVerticalHeaderLabels(rows);
  axes_label_->setText(
      axes_.size() > 1
          ? tr("Across: <b>%1</b>; up: <b>%2</b>")
                .arg(QString::fromStdString(axes_[0].key), QString::fromStdString(axes_[1].key))
          : tr("Across: <b>%1</b>").arg(QString::fromStdString(axes_[0].key)));
  grid_->horizontalHeader()->setToolTip(QString::fromStdString(axes_[0].key));
  if (axes_.size() > 1) grid_->verticalHeader()->setToolTip(QString::fromStdString(axes_[1].key));
  for (int k = 0; k < n0 * n1; ++k) {
    const auto [r, c] = cellOf(k);
    auto* item = new QTableWidgetItem(QString());
    item->setTextAlignment(Qt::AlignCenter);
    grid_->setItem(r, c, item);
  }
  repaintGrid();
}

double DesignStudyDialog::metricOf(const PointState& p) const {
  const auto m = static_cast<Metric>(metric_->currentData().toInt());
  if (m == Metric::LargestSpeed) return p.largest_speed_mps;
  if (!p.figures) return std::nan("");
  const GaitEnergy& e = p.figures->summary.energy;
  switch (m) {
    case Metric::Cost: return p.cost_J;
    case Metric::WorkPerMetre: return e.positive_work_per_m_J_per_m;
    case Metric::ElectricalPerMetre: return e.electrical_energy_per_m_J_per_m;
    case Metric::CostOfTransport: return e.cost_of_transport;
    case Metric::PeakTorqueFraction: return p.figures->max_torque_fraction;
    case Metric::HalfStep: return p.half_step_m;
    default: return std::nan("");
  }
}

int DesignStudyDialog::reportedPoints() const {
  return static_cast<int>(std::count_if(points_.begin(), points_.end(),
                                        [](const PointState& p) { return p.reported; }));
}

bool DesignStudyDialog::feasibleFor(const PointState& p) const {
  // The largest speed's point is "feasible" when its speed sweep found one (as the chart's
  // and the CLI's plots), the other metrics' when the point's own solve is.
  if (static_cast<Metric>(metric_->currentData().toInt()) == Metric::LargestSpeed)
    return std::isfinite(p.largest_speed_mps);
  return p.feasible;
}

double DesignStudyDialog::valueOf(int index) const {
  if (index < 0 || index >= static_cast<int>(points_.size())) return std::nan("");
  return metricOf(points_[static_cast<size_t>(index)]);
}

QString DesignStudyDialog::tooltipOf(int k) const {
  const PointState& p = points_[static_cast<size_t>(k)];
  QString t;
  const int n0 = static_cast<int>(axes_[0].values.size());
  for (size_t a = 0; a < axes_.size(); ++a) {
    const int i = a == 0 ? k % n0 : k / n0;
    t += QStringLiteral("%1 = %2<br>")
             .arg(QString::fromStdString(axes_[a].key).toHtmlEscaped(),
                  number(axes_[a].values[static_cast<size_t>(i)]));
  }
  if (!p.reported) return t + tr("not solved yet");
  if (!p.error.isEmpty()) return t + tr("not posed: %1").arg(p.error.toHtmlEscaped());
  t += tr("<b>%1</b>, %2<br>J_Γ %3 N² m s")
           .arg(p.status, p.feasible ? tr("feasible") : tr("infeasible"), number(p.cost_J));
  if (std::isfinite(p.largest_speed_mps))
    t += tr("<br>largest feasible speed %1 m/s").arg(number(p.largest_speed_mps));
  if (p.figures) {
    const GaitEnergy& e = p.figures->summary.energy;
    t +=
        tr("<br>smallest CoP margin %1 mm").arg(number(1000 * p.figures->summary.min_cop_margin_m));
    t += tr("<br>peak torque %1 % of its limit (worst joint)")
             .arg(number(100 * p.figures->max_torque_fraction));
    t += tr("<br>joint work %1 J/m").arg(number(e.positive_work_per_m_J_per_m));
    if (std::isfinite(e.electrical_energy_per_m_J_per_m))
      t += tr("<br>electrical energy %1 J/m, cost of transport %2")
               .arg(number(e.electrical_energy_per_m_J_per_m), number(e.cost_of_transport));
  }
  if (outcome_.result && !mine_) t += tr("<br><i>click to open its gait</i>");
  return t;
}

void DesignStudyDialog::repaintGrid() {
  if (axes_.empty()) return;
  // The colour range of the feasible points (an infeasible point's J is not a gait's cost);
  // of every point while none is feasible.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  const bool any_feasible = std::any_of(points_.begin(), points_.end(), [&](const PointState& p) {
    return p.reported && feasibleFor(p) && std::isfinite(metricOf(p));
  });
  for (const PointState& p : points_) {
    const double v = metricOf(p);
    if (!std::isfinite(v) || (any_feasible && !feasibleFor(p))) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  for (int k = 0; k < static_cast<int>(points_.size()); ++k) {
    const PointState& p = points_[static_cast<size_t>(k)];
    const auto [r, c] = cellOf(k);
    QTableWidgetItem* item = grid_->item(r, c);
    if (!item) continue;
    const double v = metricOf(p);
    const double t = hi > lo ? (v - lo) / (hi - lo) : 0.5;
    if (!p.reported) {
      item->setText(QStringLiteral("…"));
      item->setBackground(QBrush());
      item->setForeground(QColor(120, 120, 120));
    } else if (!p.error.isEmpty()) {
      item->setText(tr("not posed"));
      item->setBackground(QBrush(QColor(150, 150, 150), Qt::DiagCrossPattern));
      item->setForeground(QColor(60, 60, 60));
    } else {
      const bool feasible = feasibleFor(p);
      const QColor colour = std::isfinite(v) ? viridis(t) : QColor(170, 170, 170);
      item->setText(number(v) + (feasible ? QString() : tr(" ✗")));
      // Infeasible: hatched in the value's colour, so the value still reads.
      item->setBackground(feasible ? QBrush(colour) : QBrush(colour, Qt::BDiagPattern));
      item->setForeground(feasible && colour.lightness() < 140 ? QColor(Qt::white)
                                                               : QColor(Qt::black));
    }
    item->setToolTip(tooltipOf(k));
  }
  // The colour bar: the metric's range, and what hatching means.
  const QString metric = metric_->currentText();
  const QFontMetrics fm(font());
  const int name_w = fm.horizontalAdvance(metric) + 12;
  QPixmap bar(name_w + 620, 24);
  bar.fill(Qt::transparent);
  {
    QPainter paint(&bar);
    paint.setPen(palette().color(QPalette::WindowText));
    paint.drawText(QRect(0, 0, name_w, 22), Qt::AlignLeft | Qt::AlignVCenter, metric);
    const QRect ramp(name_w + 70, 4, 240, 14);
    for (int x = 0; x < ramp.width(); ++x) {
      paint.setPen(viridis(static_cast<double>(x) / (ramp.width() - 1)));
      paint.drawLine(ramp.left() + x, ramp.top(), ramp.left() + x, ramp.bottom());
    }
    paint.setPen(palette().color(QPalette::WindowText));
    paint.drawRect(ramp.adjusted(0, 0, -1, -1));
    const bool any = std::isfinite(lo);
    paint.drawText(QRect(name_w, 0, 66, 22), Qt::AlignRight | Qt::AlignVCenter,
                   any ? number(lo) : "—");
    paint.drawText(QRect(ramp.right() + 5, 0, 70, 22), Qt::AlignLeft | Qt::AlignVCenter,
                   any ? number(hi) : "—");
    int x = ramp.right() + 80;
    for (const auto& [style, text] : {std::pair{Qt::BDiagPattern, tr("infeasible")},
                                      std::pair{Qt::DiagCrossPattern, tr("not posed")}}) {
      paint.setBrush(QBrush(QColor(90, 90, 90), style));
      paint.drawRect(x, 4, 20, 14);
      paint.drawText(QRect(x + 24, 0, 80, 22), Qt::AlignLeft | Qt::AlignVCenter, text);
      x += 110;
    }
  }
  legend_->setPixmap(bar);
  legend_->setToolTip(tr("Colour: %1, from its smallest to its largest value over the feasible "
                         "points (beyond it: the end colours). "
                         "Hatched: infeasible (its value shown with ✗); crossed: not posed.")
                          .arg(metric));
  // The chart: the same points, states and values.
  std::vector<MapChartAxis> chart_axes;
  for (const MapAxis& a : axes_) chart_axes.push_back({a.key, mapAxisTitle(a.key), a.values});
  MapChartData chart = pendingMapChartData(std::move(chart_axes), metricName());
  const bool speed = static_cast<Metric>(metric_->currentData().toInt()) == Metric::LargestSpeed;
  for (size_t k = 0; k < points_.size() && k < chart.points.size(); ++k) {
    const PointState& p = points_[k];
    MapChartPoint& c = chart.points[k];
    c.value = metricOf(p);
    c.status = p.status;
    if (!p.reported) continue;
    c.state = !p.error.isEmpty() || (speed && !std::isfinite(c.value)) ? MapPointState::NotPosed
                                                                       : MapPointState::Solved;
    c.feasible = feasibleFor(p);
  }
  chart_->setData(std::move(chart));
  grid_->setToolTip(tr("%1 across, %2 up; colour: %3")
                        .arg(QString::fromStdString(axes_[0].key),
                             axes_.size() > 1 ? QString::fromStdString(axes_[1].key) : tr("—"),
                             metric));
}

void DesignStudyDialog::onTick(const MapTick& t) {
  if (!mine_ || t.point < 0 || t.point >= static_cast<int>(points_.size())) return;
  PointState& p = points_[static_cast<size_t>(t.point)];
  if (t.phase == QLatin1String("not posed")) {
    p.reported = true;
    p.status = t.status;
    p.error = t.error;
    bar_->setValue(std::min(bar_->maximum(), bar_->value() + 1));
  } else if (t.phase == QLatin1String("max-speed")) {
    p.largest_speed_mps = t.largest_feasible_speed_mps;
  } else if (t.kept) {
    if (t.phase == QLatin1String("start"))
      bar_->setValue(std::min(bar_->maximum(), bar_->value() + 1));
    p.reported = true;
    p.feasible = t.feasible;
    p.status = t.status;
    p.cost_J = t.cost_J;
    p.half_step_m = t.half_step_m;
    p.figures = t.figures;
  }
  status_->setText(tr("%1 solves done; last: point %2 (%3), %4")
                       .arg(t.solves_done)
                       .arg(t.point)
                       .arg(t.phase, t.feasible ? tr("feasible") : tr("infeasible")));
  // One repaint for the ticks of a tenth of a second (each repaints every cell: a map of
  // thousands of points would otherwise spend its time here).
  if (!repaint_->isActive()) repaint_->start();
}

void DesignStudyDialog::onFinished(const MapOutcome& o) {
  if (!mine_) return;
  mine_ = false;
  if (!o.result) {
    outcome_ = o;
    status_->setText(tr("The map could not run: %1").arg(o.error));
    updateButtons();
    Q_EMIT mapFinished();
    return;
  }
  showMap(o, {});
  Q_EMIT mapFinished();
}

bool DesignStudyDialog::openFile(const QString& path) {
  if (mine_ && runner_->isRunning()) return false;
  MapOutcome o;
  try {
    OpenedMap opened = openMapFile(path.toStdString());
    o.prepared = opened.prepared;
    o.basis_json = studyToJson(opened.prepared->study());
    o.study_path = QString::fromStdString(opened.study_path);
    o.jobs = opened.jobs;
    o.source =
        tr("%1map file %2")
            .arg(opened.merged_shards > 0 ? tr("merged (%1 shards) ").arg(opened.merged_shards)
                                          : QString(),
                 QDir::toNativeSeparators(QFileInfo(path).absoluteFilePath()));
    o.result = std::make_shared<MapResult>(std::move(opened.result));
  } catch (const std::exception& e) {
    status_->setText(tr("Cannot open %1: %2").arg(path, QString::fromStdString(e.what())));
    throw;
  }
  // The settings as the map had them (a grid of even steps reads back as FROM:TO:STEP).
  auto rangeOf = [](const MapAxis& a) {
    const std::vector<double>& v = a.values;
    const QString key = QString::fromStdString(a.key);
    if (v.size() == 1) return QStringLiteral("%1=%2").arg(key).arg(v[0], 0, 'g', 12);
    return QStringLiteral("%1=%2:%3:%4")
        .arg(key)
        .arg(v.front(), 0, 'g', 12)
        .arg(v.back(), 0, 'g', 12)
        .arg(v[1] - v[0], 0, 'g', 12);
  };
  const MapResult& r = *o.result;
  setAxes(rangeOf(r.axes[0]), r.axes.size() > 1 ? rangeOf(r.axes[1]) : QString());
  max_speed_->setChecked(r.speed_sweep.has_value());
  clearResults();
  axes_ = r.axes;
  buildGrid();
  bar_->setRange(0, static_cast<int>(points_.size()));
  showMap(o, tr("From %1. ").arg(QDir::toNativeSeparators(path)));
  return true;
}

void DesignStudyDialog::showMap(const MapOutcome& o, const QString& prefix) {
  outcome_ = o;
  // The final figures, from the result itself (the live ones were the reported solves').
  const MapResult& r = *o.result;
  int feasible = 0;
  for (size_t k = 0; k < r.points.size() && k < points_.size(); ++k) {
    const MapPoint& mp = r.points[k];
    PointState& p = points_[k];
    p.reported = true;
    p.error = QString::fromStdString(mp.error);
    p.status = mp.error.empty() ? QString::fromLatin1(toString(mp.solve.result.status))
                                : QStringLiteral("not posed");
    p.feasible = mp.solve.feasible;
    p.cost_J = mp.solve.result.evaluation.cost_J;
    p.half_step_m = mp.solve.result.evaluation.step.half_step_length_m;
    p.largest_speed_mps = mp.largest_feasible_speed_mps;
    p.figures = r.prepared[k] ? mapPointFigures(*r.prepared[k], mp) : std::nullopt;
    feasible += mp.solve.feasible ? 1 : 0;
  }
  bar_->setValue(bar_->maximum());
  repaintGrid();
  status_->setText(tr("%1%2 of %3 points feasible; %4 solves (%5 warm-start round%6), %7 s. "
                      "Hover a cell for its figures; click it to open its gait.")
                       .arg(prefix + (r.cancelled ? tr("Cancelled. ") : QString()))
                       .arg(feasible)
                       .arg(r.points.size())
                       .arg(r.solves)
                       .arg(r.rounds)
                       .arg(r.rounds == 1 ? "" : "s")
                       .arg(r.wall_time_s, 0, 'f', 1));
  updateButtons();
}

bool DesignStudyDialog::openPoint(int index) {
  if (mine_ || !outcome_.result || index < 0 ||
      index >= static_cast<int>(outcome_.result->points.size()))
    return false;
  const MapPoint& p = outcome_.result->points[static_cast<size_t>(index)];
  const auto& prepared = outcome_.result->prepared[static_cast<size_t>(index)];
  if (!prepared || p.solve.result.evaluation.step.t_s.empty()) {
    status_->setText(
        tr("Point %1 has no gait to open%2")
            .arg(index)
            .arg(p.error.empty() ? QString() : ": " + QString::fromStdString(p.error)));
    return false;
  }
  QStringList settings;
  for (size_t a = 0; a < axes_.size(); ++a)
    settings << QStringLiteral("%1=%2").arg(QString::fromStdString(axes_[a].key),
                                            number(p.values[a]));
  SolveOutcome o;
  try {  // from a click: nothing may escape into Qt's event loop
    o.prepared = prepared;
    o.result = std::make_shared<SolveResult>(p.solve.result);
    o.view = GaitViewData::from(*o.prepared, *o.result);
    // The map's base study: the point's result is shown as current while the editor holds
    // the study the map was run on, and its source names the point's own settings.
    o.basis_json = outcome_.basis_json;
    o.source = tr("map point %1 of the %2").arg(settings.join(", "), outcome_.source);
  } catch (const std::exception& e) {
    status_->setText(
        tr("Cannot open point %1: %2").arg(index).arg(QString::fromStdString(e.what())));
    return false;
  }
  Q_EMIT pointOpened(o);
  return true;
}

QStringList DesignStudyDialog::exportTo(const QString& dir) {
  if (!outcome_.result || !outcome_.prepared) {
    status_->setText(tr("Nothing to export yet: run a map first."));
    return {};
  }
  try {
    std::vector<std::pair<std::string, std::string>> files;
    std::string map_json;
    for (auto& [name, text] : mapFiles(*outcome_.prepared, *outcome_.result,
                                       outcome_.study_path.toStdString(), outcome_.jobs, false)) {
      if (name == "map.json") map_json = text;
      files.push_back(
          {QDir(dir).filePath(QString::fromStdString(name)).toStdString(), std::move(text)});
    }
    // The shown metric's chart, as `map --plots --metric` draws it from the same map.json (J
    // for a map without the largest speeds, which has no chart of them).
    std::string metric = metricName();
    if (metric == "largest_feasible_speed_mps" && !outcome_.result->speed_sweep)
      metric = "cost_J_N2ms";
    for (auto& f : renderMapPlots(nlohmann::json::parse(map_json), {metric}, dir.toStdString()))
      files.push_back(std::move(f));
    QDir().mkpath(dir);
    writeFilesAtomically(files);
    QStringList written;
    for (const auto& f : files) written << QString::fromStdString(f.first);
    status_->setText(
        tr("Wrote %1 files into %2.").arg(written.size()).arg(QDir::toNativeSeparators(dir)));
    return written;
  } catch (const std::exception& e) {
    status_->setText(tr("Cannot export the map: %1").arg(QString::fromStdString(e.what())));
    return {};
  }
}

}  // namespace gs::ui
