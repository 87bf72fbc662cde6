#include "ui/charts/map_chart.hpp"

#include <QFontMetricsF>
#include <QMouseEvent>
#include <QPaintEvent>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace gs::ui {
namespace {

using json = nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- the data -------------------------------------------------------------------------

/// How a point is drawn.
enum class Look { Blank, Colour, Infeasible, NoValue };

Look lookOf(const MapChartData& d, int k) {
  const MapChartPoint& p = d.points[static_cast<std::size_t>(k)];
  if (p.state == MapPointState::Pending) return Look::Blank;
  if (d.drawnFeasible(k)) return Look::Colour;
  if (p.state == MapPointState::Solved && !p.feasible) return Look::Infeasible;
  return Look::NoValue;
}

struct Metric {
  std::string base;   // "max_torque_fraction"
  std::string joint;  // "" or the joint's name
};

const std::vector<std::string>& plainMetrics() {
  static const std::vector<std::string> m = {"cost_J_N2ms",
                                             "largest_feasible_speed_mps",
                                             "max_torque_fraction",
                                             "max_rate_fraction",
                                             "half_step_length_m",
                                             "min_cop_margin_m",
                                             "positive_work_per_m_J_per_m",
                                             "electrical_energy_per_m_J_per_m",
                                             "cost_of_transport"};
  return m;
}

bool perJoint(const std::string& base) {
  return base == "max_torque_fraction" || base == "max_rate_fraction";
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

/// `joints` null: any joint name is taken (a chart filled before the chain is known).
Metric parseMetric(const std::string& metric, const std::vector<std::string>* joints,
                   bool has_max_speed) {
  const auto colon = metric.find(':');
  Metric m{metric.substr(0, colon), colon == std::string::npos ? "" : metric.substr(colon + 1)};
  const auto& plain = plainMetrics();
  const bool known = std::find(plain.begin(), plain.end(), m.base) != plain.end();
  if (!known || (colon != std::string::npos && !perJoint(m.base))) {
    throw std::invalid_argument("metric '" + metric + "' is not one of " +
                                joinNames(mapMetricNames()));
  }
  if (colon != std::string::npos &&
      (m.joint.empty() || (joints != nullptr &&
                           std::find(joints->begin(), joints->end(), m.joint) == joints->end()))) {
    throw std::invalid_argument("metric '" + metric + "': no joint '" + m.joint +
                                "' on the chain (its joints: " +
                                (joints != nullptr ? joinNames(*joints) : std::string()) + ")");
  }
  if (m.base == "largest_feasible_speed_mps" && !has_max_speed) {
    throw std::invalid_argument("metric '" + metric +
                                "': the map has no largest feasible speeds (made without "
                                "--max-speed)");
  }
  return m;
}

double number(const json& j) {
  return j.is_number() ? j.get<double>() : kNaN;
}

QString metricTitle(const Metric& m) {
  const QString joint = QString::fromStdString(m.joint);
  if (m.base == "cost_J_N2ms") return QStringLiteral("Optimal cost J");
  if (m.base == "largest_feasible_speed_mps") return QStringLiteral("Largest feasible speed");
  if (m.base == "max_torque_fraction") {
    return m.joint.empty() ? QStringLiteral("Peak torque / effort limit, the most loaded joint")
                           : QStringLiteral("Peak torque / effort limit, %1").arg(joint);
  }
  if (m.base == "max_rate_fraction") {
    return m.joint.empty() ? QStringLiteral("Peak rate / velocity limit, the fastest joint")
                           : QStringLiteral("Peak rate / velocity limit, %1").arg(joint);
  }
  if (m.base == "half_step_length_m") return QStringLiteral("Half-step length");
  if (m.base == "positive_work_per_m_J_per_m") return QStringLiteral("Joint work per metre");
  if (m.base == "electrical_energy_per_m_J_per_m")
    return QStringLiteral("Electrical energy per metre");
  if (m.base == "cost_of_transport") return QStringLiteral("Cost of transport (electrical)");
  return QStringLiteral("Smallest CoP margin to a sole edge");
}

QString metricLabel(const Metric& m) {
  const QString joint = QString::fromStdString(m.joint.empty() ? "max over joints" : m.joint);
  if (m.base == "cost_J_N2ms") return QStringLiteral("J (N² m s)");
  if (m.base == "largest_feasible_speed_mps") return QStringLiteral("largest feasible speed (m/s)");
  if (m.base == "max_torque_fraction")
    return QStringLiteral("peak |Γ| / effort limit, %1 (–)").arg(joint);
  if (m.base == "max_rate_fraction")
    // Not "q̇": a combining dot is drawn astray in rotated text.
    return QStringLiteral("peak |dq/dt| / velocity limit, %1 (–)").arg(joint);
  if (m.base == "half_step_length_m") return QStringLiteral("half-step length d (m)");
  if (m.base == "positive_work_per_m_J_per_m")
    return QStringLiteral("positive joint work per metre (J/m)");
  if (m.base == "electrical_energy_per_m_J_per_m")
    return QStringLiteral("electrical energy per metre (J/m)");
  if (m.base == "cost_of_transport") return QStringLiteral("cost of transport E / (m g d) (–)");
  return QStringLiteral("min CoP margin (m)");
}

// ---- drawing helpers ----------------------------------------------------------------------

QFont baseFont() {
  QFont f;
  f.setPixelSize(13);  // logical pixels: the same in a PNG, an SVG and on screen
  return f;
}
QFont titleFont() {
  QFont f = baseFont();
  f.setPixelSize(17);
  f.setBold(true);
  return f;
}

/// "Nice" ticks (1, 2, 5 x 10^k apart) inside [lo, hi], the spacing whose count is nearest
/// `count`.
std::vector<double> niceTicks(double lo, double hi, int count, double* step_out = nullptr) {
  std::vector<double> ticks;
  if (!(hi > lo) || count < 1) return ticks;
  const double raw = (hi - lo) / count, mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag, best = std::numeric_limits<double>::infinity();
  for (double f : {1.0, 2.0, 5.0, 10.0}) {
    const double off = std::abs(std::log(f * mag / raw));
    if (off < best) best = off, step = f * mag;
  }
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step)
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  if (step_out != nullptr) *step_out = step;
  return ticks;
}

QString tickText(double v, double step) {
  const int decimals = std::clamp(static_cast<int>(-std::floor(std::log10(step) + 1e-9)), 0, 9);
  return QString::number(v, 'f', decimals);
}

/// The decimals that show every one of `values` to 6 significant figures, trailing zeros
/// dropped, the same for all (a grid's labels line up: 0.20 next to 0.22).
int commonDecimals(const std::vector<double>& values) {
  int decimals = 0;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    QString t = QString::number(v, 'g', 6);
    if (t.contains(QLatin1Char('e'))) t = QString::number(v, 'f', 6);
    const auto dot = t.indexOf(QLatin1Char('.'));
    if (dot >= 0) decimals = std::max(decimals, static_cast<int>(t.size() - dot - 1));
  }
  return std::min(decimals, 6);
}
QString gridText(double v, int decimals) {
  return QString::number(v, 'f', decimals);
}
/// The decimals of the values printed in the cells: four significant figures of the
/// largest magnitude, the same for every cell.
int cellDecimals(double lo, double hi) {
  const double m = std::max(std::abs(lo), std::abs(hi));
  if (!(m > 0)) return 3;
  return std::clamp(3 - static_cast<int>(std::floor(std::log10(m))), 0, 6);
}

/// Hatching lines of slope +1 (`rising`: "/") or −1 ("\") clipped to `r` by hand (the SVG
/// generator has no pattern brushes); anchored to the painter's origin, so neighbouring cells'
/// lines run on.
void hatch(QPainter& p, const QRectF& r, double spacing, bool rising) {
  const double d = spacing * std::sqrt(2.0);
  if (rising) {  // x + y = c (screen y downwards)
    for (double c = std::ceil((r.left() + r.top()) / d) * d; c <= r.right() + r.bottom(); c += d) {
      const double xa = std::max(r.left(), c - r.bottom()), xb = std::min(r.right(), c - r.top());
      if (xb > xa) p.drawLine(QPointF(xa, c - xa), QPointF(xb, c - xb));
    }
  } else {  // x − y = c
    for (double c = std::ceil((r.left() - r.bottom()) / d) * d; c <= r.right() - r.top(); c += d) {
      const double xa = std::max(r.left(), c + r.top()), xb = std::min(r.right(), c + r.bottom());
      if (xb > xa) p.drawLine(QPointF(xa, xa - c), QPointF(xb, xb - c));
    }
  }
}

const QColor kInfeasibleFill("#d9d9d9"), kInfeasibleHatch("#6e6e6e"), kNoValueFill("#ffffff"),
    kNoValueHatch("#9a9a9a"), kPendingFill("#f2f2f2"), kBoundary("#e4002b"), kLine("#1f77b4"),
    kAxis("#333333"), kGridLine("#e3e3e3");

void paintCell(QPainter& p, const QRectF& r, Look look, const QColor& colour) {
  p.setPen(Qt::NoPen);
  switch (look) {
    case Look::Colour: p.fillRect(r, colour); break;
    case Look::Blank: p.fillRect(r, kPendingFill); break;
    case Look::Infeasible:
      p.fillRect(r, kInfeasibleFill);
      p.setPen(QPen(kInfeasibleHatch, 1.2));
      hatch(p, r, 6.0, false);
      break;
    case Look::NoValue:
      p.fillRect(r, kNoValueFill);
      p.setPen(QPen(kNoValueHatch, 1.0));
      hatch(p, r, 7.0, false);
      hatch(p, r, 7.0, true);
      break;
  }
}

/// Text centred on `at`, rotated 90° anticlockwise when `vertical`.
void drawText(QPainter& p, const QPointF& at, const QString& text, bool vertical = false) {
  const QFontMetricsF fm(p.font());
  const double w = fm.horizontalAdvance(text), h = fm.height();
  p.save();
  p.translate(at);
  if (vertical) p.rotate(-90);
  p.drawText(QRectF(-w / 2 - 2, -h / 2, w + 4, h), Qt::AlignCenter, text);
  p.restore();
}

/// Which labels of `n` evenly spaced ticks `spacing_px` apart to draw so that labels of
/// `label_px` (width or height) keep a gap: every k-th, from the first.
int labelStride(int n, double spacing_px, double label_px) {
  if (n <= 1 || spacing_px <= 0) return 1;
  return std::max(1, static_cast<int>(std::ceil((label_px + 10.0) / spacing_px)));
}

/// An upward triangle centred on `at` (a lower bound: "may be higher").
void drawTriangle(QPainter& p, const QPointF& at, double r) {
  const QPointF pts[3] = {at + QPointF(0, -r), at + QPointF(r * 0.95, r * 0.7),
                          at + QPointF(-r * 0.95, r * 0.7)};
  p.drawPolygon(pts, 3);
}

struct LegendEntry {
  enum Kind { Swatch, Line, DashedLine, FilledDot, HollowDot, Cross, Triangle } kind;
  Look look = Look::Colour;
  QString text;
};

/// The legend's entries in one row centred in `band`; a row wider than the band (a small
/// widget) is drawn in a smaller font, down to 8 pixels.
void paintLegend(QPainter& p, const QRectF& band, const std::vector<LegendEntry>& entries) {
  const double sw = 22, gap = 6, between = 22;
  auto width = [&](const QFontMetricsF& fm) {
    double total = -between;
    for (const LegendEntry& e : entries) total += sw + gap + fm.horizontalAdvance(e.text) + between;
    return total;
  };
  QFont font = p.font();
  while (font.pixelSize() > 8 && width(QFontMetricsF(font)) > band.width() - 16)
    font.setPixelSize(font.pixelSize() - 1);
  p.setFont(font);
  const QFontMetricsF fm(font);
  const double total = width(fm);
  double x = band.center().x() - total / 2;
  const double cy = band.center().y();
  for (const LegendEntry& e : entries) {
    const QRectF mark(x, cy - 7, sw, 14);
    p.save();
    switch (e.kind) {
      case LegendEntry::Swatch:
        paintCell(p, mark, e.look, viridis(0.6));
        p.setPen(QPen(kAxis, 0.8));
        p.setBrush(Qt::NoBrush);
        p.drawRect(mark);
        break;
      case LegendEntry::Line:
        p.setPen(QPen(kBoundary, 2.6));
        p.drawLine(QPointF(mark.left(), cy), QPointF(mark.right(), cy));
        break;
      case LegendEntry::DashedLine:
        p.setPen(QPen(kBoundary, 1.6, Qt::DashLine));
        p.drawLine(QPointF(mark.left(), cy), QPointF(mark.right(), cy));
        break;
      case LegendEntry::FilledDot:
        p.setPen(QPen(kLine, 1.6));
        p.drawLine(QPointF(mark.left(), cy), QPointF(mark.right(), cy));
        p.setBrush(kLine);
        p.drawEllipse(QPointF(mark.center().x(), cy), 4.5, 4.5);
        break;
      case LegendEntry::HollowDot:
        p.setPen(QPen(kLine, 1.8));
        p.setBrush(Qt::white);
        p.drawEllipse(QPointF(mark.center().x(), cy), 4.5, 4.5);
        break;
      case LegendEntry::Triangle:
        p.setPen(QPen(kAxis, 1.0));
        p.setBrush(e.look == Look::Colour ? kLine : kAxis);
        drawTriangle(p, QPointF(mark.center().x(), cy), 6.0);
        break;
      case LegendEntry::Cross:
        p.setPen(QPen(QColor("#777777"), 1.8));
        p.drawLine(QPointF(mark.center().x() - 4.5, cy - 4.5),
                   QPointF(mark.center().x() + 4.5, cy + 4.5));
        p.drawLine(QPointF(mark.center().x() - 4.5, cy + 4.5),
                   QPointF(mark.center().x() + 4.5, cy - 4.5));
        break;
    }
    p.restore();
    p.setPen(kAxis);
    const double tw = fm.horizontalAdvance(e.text);
    p.drawText(QRectF(x + sw + gap, cy - fm.height() / 2, tw + 2, fm.height()),
               Qt::AlignLeft | Qt::AlignVCenter, e.text);
    x += sw + gap + tw + between;
  }
}

struct Present {
  bool colour = false, infeasible = false, no_value = false, pending = false;
  bool infeasible_without_value = false;  // 1-D: drawn at the bottom
  bool lower_bound = false;
};
Present present(const MapChartData& d) {
  Present s;
  for (int k = 0; k < static_cast<int>(d.points.size()); ++k) {
    switch (lookOf(d, k)) {
      case Look::Colour:
        s.colour = true;
        if (d.points[static_cast<std::size_t>(k)].lower_bound) s.lower_bound = true;
        break;
      case Look::Infeasible:
        s.infeasible = true;
        if (!std::isfinite(d.points[static_cast<std::size_t>(k)].value))
          s.infeasible_without_value = true;
        break;
      case Look::NoValue: s.no_value = true; break;
      case Look::Blank: s.pending = true; break;
    }
  }
  return s;
}

/// The range of the values drawn: 2-D the feasible ones (the colour bar), 1-D every finite
/// one (the value axis); widened when flat, [0, 1] when there is none.
std::pair<double, double> valueRange(const MapChartData& d, bool feasible_only) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int k = 0; k < static_cast<int>(d.points.size()); ++k) {
    const MapChartPoint& p = d.points[static_cast<std::size_t>(k)];
    if (!std::isfinite(p.value) || p.state != MapPointState::Solved) continue;
    if (feasible_only && !d.drawnFeasible(k)) continue;
    lo = std::min(lo, p.value), hi = std::max(hi, p.value);
  }
  if (!(lo <= hi)) return {0.0, 1.0};
  if (hi - lo <= 1e-9 * std::max(1.0, std::abs(lo))) {
    const double pad = lo == 0.0 ? 0.5 : 0.05 * std::abs(lo);
    lo -= pad, hi += pad;
  }
  return {lo, hi};
}

// The layout's bands, in logical pixels.
constexpr double kMargin = 14, kColourBarWidth = 18, kColourBarGap = 22, kTickLength = 5;

struct Bands {
  QRectF title, legend, plot;
};

Bands bands(const QRectF& target, double left, double right, double bottom) {
  const QFontMetricsF tf(titleFont()), bf(baseFont());
  Bands b;
  b.title = QRectF(target.left(), target.top() + kMargin * 0.6, target.width(), tf.height() + 6);
  b.legend = QRectF(target.left(), target.bottom() - kMargin * 0.6 - bf.height() - 8,
                    target.width(), bf.height() + 8);
  const double top = b.title.bottom() + 12, bot = b.legend.top() - bottom;
  b.plot = QRectF(QPointF(target.left() + kMargin + left, top),
                  QPointF(target.right() - kMargin - right, bot));
  return b;
}

/// About one tick per 45 pixels of `length_px`, from 2 to 6 (NaN: 6).
int tickCount(double length_px) {
  return std::isfinite(length_px) ? std::clamp(static_cast<int>(length_px / 45.0), 2, 6) : 6;
}

std::vector<std::pair<double, QString>> colourBarTicks(double lo, double hi, int count = 6) {
  double step = 1;
  std::vector<double> t = niceTicks(lo, hi, count, &step);
  std::vector<std::pair<double, QString>> out;
  for (double v : t) out.emplace_back(v, tickText(v, step));
  return out;
}

/// The margins the axes' labels need: left (value or second-axis ticks and title), right
/// (colour bar), bottom (first-axis ticks and title).
struct Margins {
  double left = 0, right = 0, bottom = 0;
};
Margins margins(const MapChartData& d, bool two_d, double lo, double hi) {
  const QFontMetricsF fm(baseFont());
  Margins m;
  double tick_w = 0;
  if (two_d) {
    const int dec = commonDecimals(d.axes[1].values);
    for (double v : d.axes[1].values)
      tick_w = std::max(tick_w, fm.horizontalAdvance(gridText(v, dec)));
    double bar_w = 0;
    for (const auto& [v, text] : colourBarTicks(lo, hi))
      bar_w = std::max(bar_w, fm.horizontalAdvance(text));
    m.right = kColourBarGap + kColourBarWidth + kTickLength + 4 + bar_w + 10 + fm.height();
  } else {
    double step = 1;
    for (double v : niceTicks(lo, hi, 6, &step))
      tick_w = std::max(tick_w, fm.horizontalAdvance(tickText(v, step)));
    m.right = 12;
  }
  m.left = fm.height() + 10 + tick_w + kTickLength + 4;
  m.bottom = kTickLength + 4 + fm.height() + 6 + fm.height() + 8;
  return m;
}

}  // namespace

// ---- MapChartData ------------------------------------------------------------------------

int MapChartData::columns() const {
  return axes.empty() ? 0 : static_cast<int>(axes[0].values.size());
}
int MapChartData::rows() const {
  return axes.size() < 2 ? 1 : static_cast<int>(axes[1].values.size());
}
bool MapChartData::drawnFeasible(int index) const {
  const MapChartPoint& p = points.at(static_cast<std::size_t>(index));
  return p.state == MapPointState::Solved && p.feasible && std::isfinite(p.value);
}
void MapChartData::check() const {
  if (axes.empty() || axes.size() > 2)
    throw std::invalid_argument("map chart: expected one or two axes, not " +
                                std::to_string(axes.size()));
  for (const MapChartAxis& a : axes) {
    if (a.values.empty())
      throw std::invalid_argument("map chart: axis " + a.key + " has no values");
  }
  const auto n = static_cast<std::size_t>(columns()) * static_cast<std::size_t>(rows());
  if (points.size() != n) {
    throw std::invalid_argument("map chart: " + std::to_string(points.size()) +
                                " points for a grid of " + std::to_string(n));
  }
}

QString describeMapPoint(const MapChartData& d, int index) {
  const MapChartPoint& p = d.points.at(static_cast<std::size_t>(index));
  QStringList lines;
  int rest = index;
  for (const MapChartAxis& a : d.axes) {
    const auto n = static_cast<int>(a.values.size());
    lines << QStringLiteral("%1: %2").arg(
        a.title,
        gridText(a.values.at(static_cast<std::size_t>(rest % n)), commonDecimals(a.values)));
    rest /= n;
  }
  const bool has_value = std::isfinite(p.value) && p.state == MapPointState::Solved;
  lines << QStringLiteral("%1: %2%3")
               .arg(d.metric_label, p.lower_bound ? QStringLiteral("≥ ") : QString(),
                    has_value ? QString::number(p.value, 'g', 6) : QStringLiteral("none"));
  if (p.state == MapPointState::Pending)
    lines << QStringLiteral("not solved yet");
  else if (p.state == MapPointState::NotPosed)
    lines << (p.status.isEmpty() ? QStringLiteral("no value") : p.status);
  else
    lines << QStringLiteral("%1, %2").arg(
        p.status.isEmpty() ? QStringLiteral("solved") : p.status,
        d.drawnFeasible(index) ? QStringLiteral("feasible") : QStringLiteral("infeasible"));
  return lines.join(QLatin1Char('\n'));
}

MapChartData pendingMapChartData(std::vector<MapChartAxis> axes, const std::string& metric) {
  MapChartData d;
  d.axes = std::move(axes);
  for (MapChartAxis& a : d.axes) {
    if (a.title.isEmpty()) a.title = mapAxisTitle(a.key);
  }
  const Metric m = parseMetric(metric, nullptr, true);
  d.metric = metric;
  d.title = metricTitle(m);
  d.metric_label = metricLabel(m);
  d.points.resize(static_cast<std::size_t>(d.columns()) * static_cast<std::size_t>(d.rows()));
  d.check();
  return d;
}

QString mapAxisTitle(const std::string& key) {
  struct Known {
    const char* key;
    const char* title;
  };
  static const Known known[] = {
      {"timing.step_duration_s", "step duration T_s (s)"},
      {"timing.samples", "samples per step (count)"},
      {"timing.segments", "spline segments n (count)"},
      {"speed.imposed_mps", "imposed speed v (m/s)"},
      {"contact.friction_coefficient", "friction coefficient μ (–)"},
      {"contact.sole_length_m", "sole length (m)"},
      {"contact.sole_width_m", "sole width (m)"},
      {"geometry.max_hip_ankle_distance_m", "max hip–ankle distance (m)"},
      {"geometry.min_lateral_gap_m", "min lateral gap between the feet (m)"},
      {"geometry.swing_clearance_m", "swing foot clearance (m)"},
      {"geometry.min_normal_force_N", "min normal force (N)"},
  };
  for (const Known& k : known) {
    if (key == k.key) return QString::fromUtf8(k.title);
  }
  struct Unit {
    const char* suffix;
    const char* unit;
  };
  // Longest first: "_radps" before "_rad" and "_s", "_mps" before "_s".
  static const Unit units[] = {
      {"_radps", "rad/s"}, {"_mps", "m/s"}, {"_rad", "rad"}, {"_NmpA", "N m/A"}, {"_ohm", "Ω"},
      {"_Nm", "N m"},      {"_kg", "kg"},   {"_m", "m"},     {"_N", "N"},        {"_s", "s"}};
  std::string name = key, unit;
  for (const Unit& u : units) {
    const std::string suffix = u.suffix;
    if (name.size() > suffix.size() && name.ends_with(suffix)) {
      name.resize(name.size() - suffix.size());
      unit = u.unit;
      break;
    }
  }
  // Joint limits: joints.<joint>.<limit>, joints.*.<limit>.
  if (key.rfind("joints.", 0) == 0) {
    const std::string rest = key.substr(7);
    const auto dot = rest.rfind('.');
    if (dot != std::string::npos) {
      const std::string joint = rest.substr(0, dot), field = rest.substr(dot + 1);
      const char* what = field == "lower_rad"                ? "lower limit"
                         : field == "upper_rad"              ? "upper limit"
                         : field == "velocity_radps"         ? "velocity limit"
                         : field == "effort_Nm"              ? "effort limit"
                         : field == "stall_torque_Nm"        ? "stall torque"
                         : field == "no_load_speed_radps"    ? "no-load speed"
                         : field == "torque_constant_NmpA"   ? "motor torque constant"
                         : field == "winding_resistance_ohm" ? "winding resistance"
                         : field == "gear_ratio"             ? "gear ratio"
                                                             : nullptr;
      if (what != nullptr) {
        if (unit.empty()) unit = "–";
        return QStringLiteral("%1, %2 (%3)")
            .arg(QString::fromUtf8(what),
                 joint == "*" ? QStringLiteral("all joints") : QString::fromStdString(joint),
                 QString::fromStdString(unit));
      }
    }
  }
  // A payload's mass: model.payloads.<name>.mass_kg.
  if (key.rfind("model.payloads.", 0) == 0 && key.ends_with(".mass_kg")) {
    const std::string payload = key.substr(15, key.size() - 15 - 8);
    return QStringLiteral("payload '%1' (kg)").arg(QString::fromStdString(payload));
  }
  if (unit.empty()) return QString::fromStdString(key);
  return QStringLiteral("%1 (%2)").arg(QString::fromStdString(name), QString::fromStdString(unit));
}

std::vector<std::string> mapMetricNames() {
  return {"cost_J_N2ms",
          "largest_feasible_speed_mps",
          "max_torque_fraction",
          "max_torque_fraction:<joint>",
          "max_rate_fraction",
          "max_rate_fraction:<joint>",
          "half_step_length_m",
          "min_cop_margin_m",
          "positive_work_per_m_J_per_m",
          "electrical_energy_per_m_J_per_m",
          "cost_of_transport"};
}

void checkMapMetric(const std::string& metric, const std::vector<std::string>& joints,
                    bool has_max_speed) {
  (void)parseMetric(metric, &joints, has_max_speed);
}

namespace {
void fillPoints(MapChartData& d, const Metric& m, const json& points);
}  // namespace

MapChartData mapChartData(const json& map, const std::string& metric) {
  if (!map.is_object() || map.value("format", std::string()) != "gaitstudio.map" ||
      map.value("version", 0) != 1 || !map.contains("axes") || !map["axes"].is_array() ||
      !map.contains("points") || !map["points"].is_array()) {
    throw std::invalid_argument("not a map file (format gaitstudio.map, version 1)");
  }
  std::vector<std::string> joints;
  if (map.contains("joints") && map["joints"].is_array()) {
    for (const json& j : map["joints"]) {
      if (j.is_string()) joints.push_back(j.get<std::string>());
    }
  }
  const Metric m = parseMetric(metric, &joints, map.contains("max_speed"));
  MapChartData d;
  for (const json& a : map["axes"]) {
    MapChartAxis axis;
    axis.key = a.value("key", std::string());
    axis.title = mapAxisTitle(axis.key);
    if (a.contains("values") && a["values"].is_array()) {
      for (const json& v : a["values"]) axis.values.push_back(number(v));
    }
    d.axes.push_back(std::move(axis));
  }
  d.metric = metric;
  d.title = metricTitle(m);
  d.metric_label = metricLabel(m);
  d.points.resize(static_cast<std::size_t>(d.columns()) * static_cast<std::size_t>(d.rows()));
  d.check();
  if (map["points"].size() != d.points.size()) {
    throw std::invalid_argument("map file: " + std::to_string(map["points"].size()) +
                                " points for a grid of " + std::to_string(d.points.size()));
  }
  try {
    fillPoints(d, m, map["points"]);
  } catch (const json::exception& e) {
    throw std::invalid_argument(std::string("map file: a point is malformed (") + e.what() + ")");
  }
  return d;
}

namespace {
void fillPoints(MapChartData& d, const Metric& m, const json& points) {
  for (const json& p : points) {
    // The point's place from its index (one per axis), not from its order in the file.
    const json& index = p.at("index");
    const int i = index.at(0).get<int>(), j = d.axes.size() > 1 ? index.at(1).get<int>() : 0;
    if (i < 0 || i >= d.columns() || j < 0 || j >= d.rows())
      throw std::invalid_argument("map file: a point's index is outside the grid");
    MapChartPoint& c = d.points[static_cast<std::size_t>(d.pointIndex(i, j))];
    c.status = QString::fromStdString(p.value("status", std::string()));
    c.feasible = p.value("feasible", false);
    c.state =
        c.status == QStringLiteral("not posed") ? MapPointState::NotPosed : MapPointState::Solved;
    const json none;
    const json& solution = p.contains("solution") ? p["solution"] : none;
    if (m.base == "cost_J_N2ms") {
      if (solution.is_object()) c.value = number(solution.value("cost_J", json()));
    } else if (m.base == "half_step_length_m") {
      if (solution.is_object()) c.value = number(solution.value("half_step_length_m", json()));
    } else if (m.base == "min_cop_margin_m") {
      if (p.contains("summary")) c.value = number(p["summary"].value("min_cop_margin_m", json()));
    } else if (m.base == "positive_work_per_m_J_per_m" ||
               m.base == "electrical_energy_per_m_J_per_m" || m.base == "cost_of_transport") {
      // summary.energy (run/energy.hpp): null without the motor constants, so no value
      if (p.contains("summary") && p["summary"].contains("energy"))
        c.value = number(p["summary"]["energy"].value(m.base, json()));
    } else if (perJoint(m.base)) {
      if (p.contains("joints") && p["joints"].is_object()) {
        const std::string field = m.base;
        for (const auto& [name, figures] : p["joints"].items()) {
          if (!m.joint.empty() && name != m.joint) continue;
          const double x = number(figures.value(field, json()));
          if (std::isfinite(x)) c.value = std::isfinite(c.value) ? std::max(c.value, x) : x;
        }
      }
    } else {  // largest_feasible_speed_mps: feasible when the point's speed sweep found one
      if (c.state == MapPointState::Solved && p.contains("largest_feasible_speed_mps")) {
        c.value = number(p["largest_feasible_speed_mps"]);
        c.feasible = std::isfinite(c.value);
        c.lower_bound =
            c.feasible && !std::isfinite(number(p.value("smallest_infeasible_speed_mps", json())));
      } else {
        c.state = c.state == MapPointState::Solved ? MapPointState::NotPosed : c.state;
        c.feasible = false;
      }
    }
  }
}
}  // namespace

std::vector<MapEdge> feasibilityBoundary(const MapChartData& d) {
  d.check();
  std::vector<MapEdge> edges;
  const int nx = d.columns(), ny = d.rows();
  auto infeasible = [&](int k) { return lookOf(d, k) == Look::Infeasible; };
  auto differ = [&](int a, int b) {
    return (d.drawnFeasible(a) && infeasible(b)) || (d.drawnFeasible(b) && infeasible(a));
  };
  for (int i = 0; i + 1 < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      if (differ(d.pointIndex(i, j), d.pointIndex(i + 1, j)))
        edges.push_back({i + 1, j, i + 1, j + 1});
    }
  }
  for (int j = 0; j + 1 < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      if (differ(d.pointIndex(i, j), d.pointIndex(i, j + 1)))
        edges.push_back({i, j + 1, i + 1, j + 1});
    }
  }
  return edges;
}

// ---- geometry ------------------------------------------------------------------------------

QRectF MapChartGeometry::cellRect(int column, int row) const {
  const double w = plot_px.width() / columns, h = plot_px.height() / rows;
  return {plot_px.left() + column * w, plot_px.bottom() - (row + 1) * h, w, h};
}

QPointF MapChartGeometry::pointPosition(double setting, double value) const {
  const double fx = (setting - setting_lo) / (setting_hi - setting_lo),
               fy = (value - value_lo) / (value_hi - value_lo);
  return {plot_px.left() + fx * plot_px.width(), plot_px.bottom() - fy * plot_px.height()};
}

std::optional<int> MapChartGeometry::pointAt(const QPointF& p, const MapChartData& d) const {
  if (!plot_px.contains(p) || columns < 1 || rows < 1) return std::nullopt;
  if (two_d) {
    const int i = std::clamp(
        static_cast<int>(std::floor((p.x() - plot_px.left()) / plot_px.width() * columns)), 0,
        columns - 1);
    const int j = std::clamp(
        static_cast<int>(std::floor((plot_px.bottom() - p.y()) / plot_px.height() * rows)), 0,
        rows - 1);
    return d.pointIndex(i, j);
  }
  // 1-D: the nearest setting in x.
  const std::vector<double>& v = d.axes[0].values;
  int best = 0;
  double best_dx = std::numeric_limits<double>::infinity();
  for (int i = 0; i < static_cast<int>(v.size()); ++i) {
    const double dx = std::abs(pointPosition(v[static_cast<std::size_t>(i)], value_lo).x() - p.x());
    if (dx < best_dx) best_dx = dx, best = i;
  }
  return best;
}

MapChartGeometry mapChartGeometry(const MapChartData& d, const QRectF& target) {
  d.check();
  MapChartGeometry g;
  g.columns = d.columns();
  g.rows = d.rows();
  g.two_d = d.axes.size() == 2;
  std::tie(g.value_lo, g.value_hi) = valueRange(d, g.two_d);
  if (!g.two_d) {
    const double pad = 0.08 * (g.value_hi - g.value_lo);
    g.value_lo -= pad, g.value_hi += pad;
    const std::vector<double>& v = d.axes[0].values;
    g.setting_lo = v.front(), g.setting_hi = v.back();
    const double span = g.setting_hi - g.setting_lo;
    const double sp = span > 0 ? 0.04 * span : std::max(0.05 * std::abs(g.setting_lo), 0.5);
    g.setting_lo -= sp, g.setting_hi += sp;
  }
  const Margins m = margins(d, g.two_d, g.value_lo, g.value_hi);
  const Bands b = bands(target, m.left, m.right, m.bottom);
  g.plot_px = b.plot;
  g.title_px = b.title;
  g.legend_px = b.legend;
  if (g.two_d) {
    g.colour_bar_px = QRectF(g.plot_px.right() + kColourBarGap, g.plot_px.top(), kColourBarWidth,
                             g.plot_px.height());
  }
  return g;
}

QColor viridis(double t) {
  // matplotlib's viridis at 0, 1/8, …, 1, interpolated linearly in between.
  static constexpr std::array<std::array<int, 3>, 9> kStops = {{{68, 1, 84},
                                                                {71, 45, 123},
                                                                {59, 82, 139},
                                                                {44, 114, 142},
                                                                {33, 145, 140},
                                                                {40, 174, 128},
                                                                {94, 201, 98},
                                                                {173, 220, 48},
                                                                {253, 231, 37}}};
  if (!std::isfinite(t)) t = 0;
  t = std::clamp(t, 0.0, 1.0) * 8.0;
  const int i = std::min(7, static_cast<int>(t));
  const double f = t - i;
  auto mix = [&](int c) {
    return static_cast<int>(
        std::lround(kStops[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)] * (1 - f) +
                    kStops[static_cast<std::size_t>(i) + 1][static_cast<std::size_t>(c)] * f));
  };
  return {mix(0), mix(1), mix(2)};
}

// ---- painting --------------------------------------------------------------------------------

namespace {

void paint2D(QPainter& p, const MapChartData& d, const MapChartGeometry& g,
             std::optional<int> highlight) {
  const QFontMetricsF fm(p.font());
  const double span = g.value_hi - g.value_lo;
  auto colourOf = [&](double v) { return viridis((v - g.value_lo) / span); };
  const double cw = g.plot_px.width() / g.columns, ch = g.plot_px.height() / g.rows;
  // Values in the cells when they fit, all with the same decimals.
  const int cell_decimals = cellDecimals(g.value_lo, g.value_hi);
  auto cellText = [&](double v) {
    if (std::abs(v) < 0.5 * std::pow(10.0, -cell_decimals)) v = 0.0;  // no "-0.000"
    return QString::number(v, 'f', cell_decimals);
  };
  double text_w = 0;
  for (int k = 0; k < static_cast<int>(d.points.size()); ++k) {
    if (d.drawnFeasible(k))
      text_w = std::max(
          text_w, fm.horizontalAdvance(cellText(d.points[static_cast<std::size_t>(k)].value)));
  }
  const bool values_fit = text_w + 8 <= cw && fm.height() + 4 <= ch;
  for (int j = 0; j < g.rows; ++j) {
    for (int i = 0; i < g.columns; ++i) {
      const int k = d.pointIndex(i, j);
      const QRectF r = g.cellRect(i, j);
      const Look look = lookOf(d, k);
      const double v = d.points[static_cast<std::size_t>(k)].value;
      const QColor c = look == Look::Colour ? colourOf(v) : QColor();
      paintCell(p, r, look, c);
      const double luma = 0.299 * c.redF() + 0.587 * c.greenF() + 0.114 * c.blueF();
      const QColor ink = luma < 0.5 ? QColor(Qt::white) : QColor(Qt::black);
      if (look == Look::Colour && values_fit) {
        p.setPen(ink);
        p.drawText(
            r, Qt::AlignCenter,
            (d.points[static_cast<std::size_t>(k)].lower_bound ? QStringLiteral("≥ ") : QString()) +
                cellText(v));
      }
      if (look == Look::Colour && d.points[static_cast<std::size_t>(k)].lower_bound) {
        const double rt = std::clamp(std::min(r.width(), r.height()) * 0.12, 2.5, 6.0);
        p.setPen(Qt::NoPen);
        p.setBrush(ink);
        drawTriangle(p, QPointF(r.right() - rt - 3, r.top() + rt + 3), rt);
        p.setBrush(Qt::NoBrush);
      }
    }
  }
  // Thin white lines between the cells.
  p.setPen(QPen(Qt::white, 1.0));
  for (int i = 1; i < g.columns; ++i) {
    const double x = g.plot_px.left() + i * cw;
    p.drawLine(QPointF(x, g.plot_px.top()), QPointF(x, g.plot_px.bottom()));
  }
  for (int j = 1; j < g.rows; ++j) {
    const double y = g.plot_px.bottom() - j * ch;
    p.drawLine(QPointF(g.plot_px.left(), y), QPointF(g.plot_px.right(), y));
  }
  // The boundary, along the cell edges.
  QPen boundary(kBoundary, 3.0);
  boundary.setCapStyle(Qt::RoundCap);
  p.setPen(boundary);
  for (const MapEdge& e : feasibilityBoundary(d)) {
    p.drawLine(QPointF(g.plot_px.left() + e.x0 * cw, g.plot_px.bottom() - e.y0 * ch),
               QPointF(g.plot_px.left() + e.x1 * cw, g.plot_px.bottom() - e.y1 * ch));
  }
  p.setPen(QPen(kAxis, 1.0));
  p.setBrush(Qt::NoBrush);
  p.drawRect(g.plot_px);
  if (highlight && *highlight >= 0 && *highlight < static_cast<int>(d.points.size())) {
    const int i = *highlight % g.columns, j = *highlight / g.columns;
    p.setPen(QPen(Qt::black, 2.5));
    p.drawRect(g.cellRect(i, j).adjusted(1.5, 1.5, -1.5, -1.5));
  }

  // Ticks at the grid values, labels thinned to fit.
  p.setPen(QPen(kAxis, 1.0));
  const std::vector<double>& xv = d.axes[0].values;
  const std::vector<double>& yv = d.axes[1].values;
  const int xdec = commonDecimals(xv);
  auto valueText = [&](double v) { return gridText(v, xdec); };
  double xw = 0;
  for (double v : xv) xw = std::max(xw, fm.horizontalAdvance(valueText(v)));
  const int xs = labelStride(g.columns, cw, xw), ys = labelStride(g.rows, ch, fm.height());
  for (int i = 0; i < g.columns; ++i) {
    const double x = g.cellRect(i, 0).center().x();
    p.drawLine(QPointF(x, g.plot_px.bottom()), QPointF(x, g.plot_px.bottom() + kTickLength));
    if (i % xs == 0) {
      drawText(p, QPointF(x, g.plot_px.bottom() + kTickLength + 2 + fm.height() / 2),
               valueText(xv[static_cast<std::size_t>(i)]));
    }
  }
  double yw = 0;
  for (int j = 0; j < g.rows; ++j) {
    const double y = g.cellRect(0, j).center().y();
    p.drawLine(QPointF(g.plot_px.left() - kTickLength, y), QPointF(g.plot_px.left(), y));
    if (j % ys == 0) {
      const QString t = gridText(yv[static_cast<std::size_t>(j)], commonDecimals(yv));
      const double w = fm.horizontalAdvance(t);
      yw = std::max(yw, w);
      p.drawText(QRectF(g.plot_px.left() - kTickLength - 4 - w - 2, y - fm.height() / 2, w + 2,
                        fm.height()),
                 Qt::AlignRight | Qt::AlignVCenter, t);
    }
  }
  drawText(p,
           QPointF(g.plot_px.center().x(),
                   g.plot_px.bottom() + kTickLength + 4 + fm.height() + 6 + fm.height() / 2),
           d.axes[0].title);
  drawText(p,
           QPointF(g.plot_px.left() - kTickLength - 4 - yw - 10 - fm.height() / 2,
                   g.plot_px.center().y()),
           d.axes[1].title, true);

  // The colour bar: the feasible values' range, bottom to top.
  const QRectF bar = g.colour_bar_px;
  const Present s = present(d);
  constexpr int kSlices = 96;
  for (int n = 0; n < kSlices; ++n) {
    const double h = bar.height() / kSlices;
    const QRectF slice(bar.left(), bar.bottom() - (n + 1) * h, bar.width(), h + 0.6);
    p.fillRect(slice, s.colour ? viridis((n + 0.5) / kSlices) : QColor("#eeeeee"));
  }
  p.setPen(QPen(kAxis, 1.0));
  p.drawRect(bar);
  double bar_label_w = 0;
  if (s.colour) {
    for (const auto& [v, text] : colourBarTicks(g.value_lo, g.value_hi, tickCount(bar.height()))) {
      const double y = bar.bottom() - (v - g.value_lo) / span * bar.height();
      p.drawLine(QPointF(bar.right(), y), QPointF(bar.right() + kTickLength, y));
      const double w = fm.horizontalAdvance(text);
      bar_label_w = std::max(bar_label_w, w);
      p.drawText(QRectF(bar.right() + kTickLength + 4, y - fm.height() / 2, w + 2, fm.height()),
                 Qt::AlignLeft | Qt::AlignVCenter, text);
    }
  } else {
    drawText(p, bar.center(), QStringLiteral("no feasible point"), true);
  }
  double max_label_w = 0;
  for (const auto& [v, text] : colourBarTicks(g.value_lo, g.value_hi, tickCount(bar.height())))
    max_label_w = std::max(max_label_w, fm.horizontalAdvance(text));
  drawText(
      p,
      QPointF(bar.right() + kTickLength + 4 + max_label_w + 10 + fm.height() / 2, bar.center().y()),
      d.metric_label, true);
}

void paint1D(QPainter& p, const MapChartData& d, const MapChartGeometry& g,
             std::optional<int> highlight) {
  const QFontMetricsF fm(p.font());
  const QRectF& r = g.plot_px;
  // Grid lines and value ticks.
  double step = 1;
  const std::vector<double> vt = niceTicks(g.value_lo, g.value_hi, tickCount(r.height()), &step);
  double yw = 0;
  for (double v : vt) {
    const double y = g.pointPosition(g.setting_lo, v).y();
    p.setPen(QPen(kGridLine, 1.0));
    p.drawLine(QPointF(r.left(), y), QPointF(r.right(), y));
    p.setPen(QPen(kAxis, 1.0));
    p.drawLine(QPointF(r.left() - kTickLength, y), QPointF(r.left(), y));
    const QString t = tickText(v, step);
    const double w = fm.horizontalAdvance(t);
    yw = std::max(yw, w);
    p.drawText(QRectF(r.left() - kTickLength - 4 - w - 2, y - fm.height() / 2, w + 2, fm.height()),
               Qt::AlignRight | Qt::AlignVCenter, t);
  }
  const std::vector<double>& xv = d.axes[0].values;
  const int n = static_cast<int>(xv.size());
  const int xdec = commonDecimals(xv);
  auto valueText = [&](double v) { return gridText(v, xdec); };
  double xw = 0;
  for (double v : xv) xw = std::max(xw, fm.horizontalAdvance(valueText(v)));
  const double spacing =
      n > 1 ? (g.pointPosition(xv[1], 0).x() - g.pointPosition(xv[0], 0).x()) : 0;
  const int xs = labelStride(n, spacing, xw);
  for (int i = 0; i < n; ++i) {
    const double x = g.pointPosition(xv[static_cast<std::size_t>(i)], g.value_lo).x();
    p.setPen(QPen(kGridLine, 1.0));
    p.drawLine(QPointF(x, r.top()), QPointF(x, r.bottom()));
    p.setPen(QPen(kAxis, 1.0));
    p.drawLine(QPointF(x, r.bottom()), QPointF(x, r.bottom() + kTickLength));
    if (i % xs == 0) {
      drawText(p, QPointF(x, r.bottom() + kTickLength + 2 + fm.height() / 2),
               valueText(xv[static_cast<std::size_t>(i)]));
    }
  }
  // The boundary: dashed, half-way between a feasible and an infeasible setting.
  p.setPen(QPen(kBoundary, 1.6, Qt::DashLine));
  for (const MapEdge& e : feasibilityBoundary(d)) {
    const double x = 0.5 * (g.pointPosition(xv[static_cast<std::size_t>(e.x0 - 1)], 0).x() +
                            g.pointPosition(xv[static_cast<std::size_t>(e.x0)], 0).x());
    p.drawLine(QPointF(x, r.top()), QPointF(x, r.bottom()));
  }
  // The line through consecutive feasible points.
  p.setPen(QPen(kLine, 1.8));
  for (int i = 0; i + 1 < n; ++i) {
    if (d.drawnFeasible(i) && d.drawnFeasible(i + 1)) {
      p.drawLine(g.pointPosition(xv[static_cast<std::size_t>(i)],
                                 d.points[static_cast<std::size_t>(i)].value),
                 g.pointPosition(xv[static_cast<std::size_t>(i) + 1],
                                 d.points[static_cast<std::size_t>(i) + 1].value));
    }
  }
  for (int i = 0; i < n; ++i) {
    const MapChartPoint& pt = d.points[static_cast<std::size_t>(i)];
    const double x = g.pointPosition(xv[static_cast<std::size_t>(i)], 0).x();
    const Look look = lookOf(d, i);
    const bool has_value = std::isfinite(pt.value) && pt.state == MapPointState::Solved;
    const QPointF at = has_value ? g.pointPosition(xv[static_cast<std::size_t>(i)], pt.value)
                                 : QPointF(x, r.bottom() - 8);
    if (look == Look::Colour && pt.lower_bound) {
      p.setPen(QPen(kLine, 1.0));
      p.setBrush(kLine);
      drawTriangle(p, at, 7.0);
    } else if (look == Look::Colour) {
      p.setPen(QPen(kLine, 1.0));
      p.setBrush(kLine);
      p.drawEllipse(at, 5.0, 5.0);
    } else if (look == Look::Infeasible) {
      p.setPen(QPen(kLine, 1.8));
      p.setBrush(Qt::white);
      p.drawEllipse(at, 5.0, 5.0);
    } else if (look == Look::NoValue) {
      p.setPen(QPen(QColor("#777777"), 1.8));
      p.drawLine(at + QPointF(-5, -5), at + QPointF(5, 5));
      p.drawLine(at + QPointF(-5, 5), at + QPointF(5, -5));
    }
    if (highlight && *highlight == i) {
      p.setPen(QPen(Qt::black, 1.5));
      p.setBrush(Qt::NoBrush);
      p.drawEllipse(at, 9.0, 9.0);
    }
  }
  p.setPen(QPen(kAxis, 1.0));
  p.setBrush(Qt::NoBrush);
  p.drawRect(r);
  drawText(
      p, QPointF(r.center().x(), r.bottom() + kTickLength + 4 + fm.height() + 6 + fm.height() / 2),
      d.axes[0].title);
  drawText(p, QPointF(r.left() - kTickLength - 4 - yw - 10 - fm.height() / 2, r.center().y()),
           d.metric_label, true);
}

}  // namespace

void paintMapChart(QPainter& p, const QRectF& target, const MapChartData& d,
                   std::optional<int> highlight) {
  const MapChartGeometry g = mapChartGeometry(d, target);
  p.save();
  p.fillRect(target, Qt::white);
  p.setFont(titleFont());
  p.setPen(Qt::black);
  p.drawText(g.title_px, Qt::AlignCenter, d.title);
  p.setFont(baseFont());
  if (g.two_d)
    paint2D(p, d, g, highlight);
  else
    paint1D(p, d, g, highlight);
  // The legend: what the marks mean, for those drawn.
  const Present s = present(d);
  std::vector<LegendEntry> legend;
  const bool any_boundary = !feasibilityBoundary(d).empty();
  // The largest feasible speed's "infeasible": its speed sweep found no feasible speed.
  const QString infeasible_text = d.metric == "largest_feasible_speed_mps"
                                      ? QStringLiteral("no feasible speed found")
                                      : QStringLiteral("infeasible");
  const QString lower_bound_text =
      QStringLiteral("feasible at the top of the speed grid (may be higher)");
  if (g.two_d) {
    if (s.lower_bound) legend.push_back({LegendEntry::Triangle, Look::Blank, lower_bound_text});
    if (s.infeasible) legend.push_back({LegendEntry::Swatch, Look::Infeasible, infeasible_text});
    if (s.no_value)
      legend.push_back({LegendEntry::Swatch, Look::NoValue,
                        QStringLiteral("no value (not posed or not solved)")});
    if (s.pending)
      legend.push_back({LegendEntry::Swatch, Look::Blank, QStringLiteral("not solved yet")});
    if (any_boundary)
      legend.push_back({LegendEntry::Line, Look::Colour, QStringLiteral("feasibility boundary")});
  } else {
    if (s.colour)
      legend.push_back({LegendEntry::FilledDot, Look::Colour, QStringLiteral("feasible")});
    if (s.lower_bound) legend.push_back({LegendEntry::Triangle, Look::Colour, lower_bound_text});
    if (s.infeasible)
      legend.push_back({LegendEntry::HollowDot, Look::Infeasible,
                        infeasible_text + (s.infeasible_without_value
                                               ? QStringLiteral(" (at the bottom: no value)")
                                               : QString())});
    if (s.no_value)
      legend.push_back({LegendEntry::Cross, Look::NoValue,
                        QStringLiteral("no value (not posed or not solved)")});
    if (any_boundary)
      legend.push_back(
          {LegendEntry::DashedLine, Look::Colour, QStringLiteral("feasibility boundary")});
  }
  paintLegend(p, g.legend_px, legend);
  p.restore();
}

QByteArray renderMapChart(const MapChartData& d, ExportFormat format, const ExportOptions& o) {
  d.check();
  ExportOptions options = o;
  if (options.title.isEmpty()) options.title = d.title;
  return renderToBytes([&](QPainter& p, const QRectF& target) { paintMapChart(p, target, d); },
                       format, options);
}

std::string mapPlotStem(const std::string& metric) {
  std::string stem = "map-" + metric;
  for (std::size_t i = 4; i < stem.size(); ++i) {
    const char c = stem[i];
    if (c == ':') {
      stem[i] = '-';
    } else if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-')) {
      stem[i] = '_';
    }
  }
  return stem;
}

std::vector<std::pair<std::string, std::string>> renderMapPlots(
    const json& map, const std::vector<std::string>& metrics, const std::string& dir) {
  std::vector<MapChartData> charts;
  for (const std::string& m : metrics) charts.push_back(mapChartData(map, m));
  std::vector<std::pair<std::string, std::string>> files;
  for (const MapChartData& d : charts) {
    for (ExportFormat f : {ExportFormat::Png, ExportFormat::Svg}) {
      const QByteArray bytes = renderMapChart(d, f);
      files.push_back(
          {(std::filesystem::path(dir) / (mapPlotStem(d.metric) + fileSuffix(f))).string(),
           std::string(bytes.constData(), static_cast<std::size_t>(bytes.size()))});
    }
  }
  return files;
}

// ---- the widget --------------------------------------------------------------------------------

MapChart::MapChart(QWidget* parent) : QWidget(parent) {
  setMouseTracking(true);
  setAttribute(Qt::WA_OpaquePaintEvent);
}

void MapChart::setData(MapChartData data) {
  data.check();
  data_ = std::move(data);
  pressed_.reset();
  hovered_.reset();
  update();
}

void MapChart::setPoint(int index, const MapChartPoint& point) {
  data_.points.at(static_cast<std::size_t>(index)) = point;
  update();
}

std::optional<int> MapChart::pointAt(const QPoint& position) const {
  if (data_.axes.empty()) return std::nullopt;
  return mapChartGeometry(data_, QRectF(rect())).pointAt(QPointF(position), data_);
}

QByteArray MapChart::render(ExportFormat format, const ExportOptions& options) const {
  return renderMapChart(data_, format, options);
}

void MapChart::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHints(QPainter::Antialiasing | QPainter::TextAntialiasing);
  if (data_.axes.empty()) {
    p.fillRect(rect(), Qt::white);
    return;
  }
  paintMapChart(p, QRectF(rect()), data_, hovered_);
}

void MapChart::mousePressEvent(QMouseEvent* e) {
  pressed_ = pointAt(e->position().toPoint());
  QWidget::mousePressEvent(e);
}

void MapChart::mouseReleaseEvent(QMouseEvent* e) {
  const std::optional<int> at = pointAt(e->position().toPoint());
  if (e->button() == Qt::LeftButton && at && pressed_ == at) Q_EMIT pointClicked(*at);
  pressed_.reset();
  QWidget::mouseReleaseEvent(e);
}

void MapChart::mouseMoveEvent(QMouseEvent* e) {
  const std::optional<int> at = pointAt(e->position().toPoint());
  if (at != hovered_) {
    hovered_ = at;
    setToolTip(at ? describeMapPoint(data_, *at) : QString());
    update();
    Q_EMIT pointHovered(at ? *at : -1);
  }
  QWidget::mouseMoveEvent(e);
}

void MapChart::leaveEvent(QEvent* e) {
  if (hovered_) {
    hovered_.reset();
    setToolTip(QString());
    update();
    Q_EMIT pointHovered(-1);
  }
  QWidget::leaveEvent(e);
}

}  // namespace gs::ui
