#include "ui/widgets/result_views.hpp"

#include <QAbstractTextDocumentLayout>
#include <QBuffer>
#include <QChartView>
#include <QColor>
#include <QDateTime>
#include <QDir>
#include <QFileInfo>
#include <QFont>
#include <QGraphicsLayout>
#include <QHBoxLayout>
#include <QLineSeries>
#include <QListWidget>
#include <QMenu>
#include <QPageSize>
#include <QPainter>
#include <QPdfWriter>
#include <QScrollArea>
#include <QSplitter>
#include <QSvgRenderer>
#include <QTextBrowser>
#include <QTextDocument>
#include <QUrl>
#include <QValueAxis>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "run/prepared_study.hpp"
#include "ui/charts/chart_export.hpp"
#include "ui/charts/cop_view.hpp"
#include "ui/charts/ground_charts.hpp"
#include "ui/charts/joint_chart.hpp"
#include "ui/charts/time_chart_view.hpp"
#include "ui/render/gait_gl_view.hpp"
#include "ui/render/offscreen.hpp"

#include <QGuiApplication>
#include <QLabel>
#include <QOpenGLContext>
#include <QVBoxLayout>

namespace gs::ui {
namespace {

/// "0.412 J/m (mechanical cost of transport 0.071)" or, electrical, "1.93 J/m: cost of
/// transport 0.33, peak 4.1 W, mean 1.2 W"; without motor constants, where to set them.
QString energyText(const GaitEnergy& e, bool electrical) {
  if (!electrical) {
    if (!std::isfinite(e.positive_work_per_m_J_per_m)) return QObject::tr("no distance walked");
    return QObject::tr("%1 J/m (mechanical cost of transport %2)")
        .arg(e.positive_work_per_m_J_per_m, 0, 'f', 3)
        .arg(e.mechanical_cost_of_transport, 0, 'f', 3);
  }
  if (!std::isfinite(e.electrical_energy_J))
    return QObject::tr(
        "needs every joint's motor (joints.<joint>.torque_constant_NmpA and "
        ".winding_resistance_ohm in the study)");
  if (!std::isfinite(e.electrical_energy_per_m_J_per_m))
    return QObject::tr("%1 J per half step (no distance walked)")
        .arg(e.electrical_energy_J, 0, 'f', 3);
  return QObject::tr("%1 J/m: cost of transport %2, peak %3 W, mean %4 W")
      .arg(e.electrical_energy_per_m_J_per_m, 0, 'f', 3)
      .arg(e.cost_of_transport, 0, 'f', 3)
      .arg(e.peak_electrical_power_W, 0, 'f', 2)
      .arg(e.mean_electrical_power_W, 0, 'f', 2);
}

QChartView* makeView(QWidget* parent) {
  auto* v = new TimeChartView(parent);
  v->setRenderHint(QPainter::Antialiasing);
  v->setMinimumHeight(110);
  return v;
}

/// Replaces the chart a view shows, deleting the old one (QChartView only releases it).
void replaceChart(QChartView* view, QChart* chart) {
  QChart* old = view->chart();
  if (auto* tv = qobject_cast<TimeChartView*>(view)) tv->forgetZoom();
  view->setChart(chart);
  delete old;
}

ExportFormat formatFromName(const QString& format) {
  const QString f = format.toLower();
  if (f == "png") return ExportFormat::Png;
  if (f == "svg") return ExportFormat::Svg;
  if (f == "pdf") return ExportFormat::Pdf;
  throw std::invalid_argument("unknown chart format '" + format.toStdString() +
                              "' (png, svg or pdf)");
}

std::string toStd(const QByteArray& b) {
  return std::string(b.constData(), static_cast<std::size_t>(b.size()));
}

}  // namespace

ResultViews::ResultViews(QWidget* parent) : QTabWidget(parent) {
  setObjectName("ResultViews");
  shown_.set();
  summary_ = new QTextBrowser(this);
  summary_->setObjectName("summary");
  summary_->setHtml(noResultHtml());
  summary_->setOpenLinks(false);  // "limit:i" links move the time cursor (summaryHtml)
  summary_->document()->setDefaultStyleSheet(
      QStringLiteral("a { color: #1a4f8b; text-decoration: none; }"));
  connect(summary_, &QTextBrowser::anchorClicked, this, [this](const QUrl& url) {
    if (url.scheme() != QLatin1String("limit")) return;
    bool ok = false;
    const int i = url.path().toInt(&ok);
    if (ok && i >= 0 && static_cast<std::size_t>(i) < view_.what_limits.size() &&
        std::isfinite(view_.what_limits[static_cast<std::size_t>(i)].time_s))
      setTime(view_.what_limits[static_cast<std::size_t>(i)].time_s);
  });
  addTab(summary_, tr("Summary"));

  auto* joints = new QWidget(this);
  auto* jl = new QHBoxLayout(joints);
  joint_list_ = new QListWidget(joints);
  joint_list_->setObjectName("jointList");
  joint_list_->setMaximumWidth(200);
  joint_list_->setToolTip(tr("Joints shown in the curves"));
  jl->addWidget(joint_list_);
  auto* split = new QSplitter(Qt::Vertical, joints);
  for (auto*& v : joint_views_) {
    v = makeView(split);
    split->addWidget(v);
  }
  jl->addWidget(split, 1);
  addTab(joints, tr("Joint curves"));
  // Two joints in two clicks: right-click for a joint alone, with its mirror, a leg or all;
  // a double-click shows that joint alone.
  joint_list_->setContextMenuPolicy(Qt::CustomContextMenu);
  connect(joint_list_, &QWidget::customContextMenuRequested, this, [this](const QPoint& at) {
    const int row = joint_list_->row(joint_list_->itemAt(at));
    if (row < 0 || row >= 12) return;
    QMenu menu(this);
    for (const auto& [label, joints] : jointChoices(row)) {
      const std::bitset<12> shown = joints;
      connect(menu.addAction(label), &QAction::triggered, this,
              [this, shown] { setJointsShown(shown); });
    }
    menu.exec(joint_list_->viewport()->mapToGlobal(at));
  });
  connect(joint_list_, &QListWidget::itemDoubleClicked, this, [this](QListWidgetItem* item) {
    const int row = joint_list_->row(item);
    if (row >= 0 && row < 12) setJointsShown(std::bitset<12>().set(static_cast<std::size_t>(row)));
  });
  connect(joint_list_, &QListWidget::itemChanged, this, [this] {
    std::bitset<12> s;
    for (int i = 0; i < joint_list_->count() && i < 12; ++i)
      s[static_cast<std::size_t>(i)] = joint_list_->item(i)->checkState() == Qt::Checked;
    if (s != shown_) setJointsShown(s);
  });

  // Small multiples: a row per joint, q | q̇ | Γ, each chart tall enough to read.
  per_joint_ = new QScrollArea(this);
  per_joint_->setObjectName("perJoint");
  per_joint_->setWidgetResizable(true);
  {
    auto* grid_body = new QWidget(per_joint_);
    auto* grid = new QVBoxLayout(grid_body);
    grid->setContentsMargins(2, 2, 2, 2);
    grid->setSpacing(0);
    for (int i = 0; i < 12; ++i) {
      per_joint_rows_[i] = new QWidget(grid_body);
      auto* row = new QHBoxLayout(per_joint_rows_[i]);
      row->setContentsMargins(0, 0, 0, 0);
      row->setSpacing(2);
      for (int q = 0; q < 3; ++q) {
        QChartView* v = makeView(per_joint_rows_[i]);
        v->setMinimumHeight(160);
        row->addWidget(v, 1);
        per_joint_views_[i][q] = v;
        connectScrub(v);
      }
      grid->addWidget(per_joint_rows_[i]);
    }
    grid->addStretch(1);
    per_joint_->setWidget(grid_body);
  }
  addTab(per_joint_, tr("Per joint"));
  connect(this, &QTabWidget::currentChanged, this, [this] {
    if (currentWidget() == per_joint_) buildPerJoint();
  });

  auto* ground = new QSplitter(Qt::Vertical, this);
  force_view_ = makeView(ground);
  friction_view_ = makeView(ground);
  ground->addWidget(force_view_);
  ground->addWidget(friction_view_);
  addTab(ground, tr("Ground reaction"));
  for (QChartView* v :
       {joint_views_[0], joint_views_[1], joint_views_[2], force_view_, friction_view_}) {
    connectScrub(v);
  }

  cop_ = new CopView(this);
  cop_->setObjectName("copView");
  addTab(cop_, tr("CoP"));

  auto* three = new QWidget(this);
  auto* tl = new QVBoxLayout(three);
  if (openGlAvailable()) {
    gl_ = new GaitGlView(three);
    gl_->setObjectName("glView");
    gl_->setMinimumSize(320, 240);
    tl->addWidget(gl_, 1);
    tl->addWidget(new GaitPlaybackBar(gl_, three));
    connect(gl_, &GaitGlView::timeChanged, this, [this](double t) { setTime(t); });
  }
  gl_message_ = new QLabel(three);
  gl_message_->setWordWrap(true);
  gl_message_->setAlignment(Qt::AlignCenter);
  if (!gl_) {
    gl_message_->setText(
        tr("The 3D view needs OpenGL 3.3, which the '%1' platform does not provide.")
            .arg(QGuiApplication::platformName()));
  }
  gl_message_->setVisible(!gl_);
  tl->addWidget(gl_message_);
  addTab(three, tr("3D"));
}

void ResultViews::connectScrub(QChartView* view) {
  // A click in a chart moves the time cursor there, within the half step being played.
  connect(static_cast<TimeChartView*>(view), &TimeChartView::timeClicked, this, [this](double t) {
    const double T = view_.step_duration_s;
    const double step = T > 0 && std::isfinite(time_s_) ? std::floor(time_s_ / T) : 0.0;
    setTime(step * T + std::clamp(t, 0.0, T > 0 ? T : t));
  });
}

std::vector<QChartView*> ResultViews::timeChartViews() const {
  std::vector<QChartView*> views = {joint_views_[0], joint_views_[1], joint_views_[2], force_view_,
                                    friction_view_};
  for (const auto& row : per_joint_views_) views.insert(views.end(), row, row + 3);
  return views;
}

void ResultViews::buildPerJoint() {
  if (per_joint_built_) return;
  per_joint_built_ = true;
  const JointQuantity q[3] = {JointQuantity::Position, JointQuantity::Velocity,
                              JointQuantity::Torque};
  for (int i = 0; i < 12; ++i) {
    for (int k = 0; k < 3; ++k) {
      JointChart* c = view_.empty() ? nullptr : new JointChart(view_, q[k], i);
      per_joint_charts_[i][k] = c;
      if (c) {
        c->legend()->hide();
        c->setMargins(QMargins(2, 0, 2, 0));
        c->layout()->setContentsMargins(0, 0, 0, 0);
        QFont f = c->titleFont();
        f.setPointSizeF(f.pointSizeF() * 0.8);
        f.setBold(false);
        c->setTitleFont(f);
        if (i < 11) c->timeAxis()->setTitleVisible(false);
        if (reference_) c->setReference(*reference_);
      }
      replaceChart(per_joint_views_[i][k], c ? static_cast<QChart*>(c) : new QChart);
    }
    per_joint_rows_[i]->setVisible(!view_.empty() && shown_[static_cast<std::size_t>(i)]);
  }
  applyStaleNote();
  setTime(time_s_);
}

bool ResultViews::openGlAvailable() {
  static const bool available = [] {
    if (QGuiApplication::platformName() == QLatin1String("offscreen") ||
        QGuiApplication::platformName() == QLatin1String("minimal")) {
      return false;  // QOpenGLWidget cannot work there (no GL integration)
    }
    QOpenGLContext ctx;
    ctx.setFormat(gaitSurfaceFormat());
    return ctx.create() && ctx.format().version() >= qMakePair(3, 3);
  }();
  return available;
}

void ResultViews::setModel(const PreparedStudy& prepared) {
  // The scene depends on the URDF and on the postures its locked joints are held at.
  std::string key = prepared.urdfPath();
  for (const LockedJoint& l : prepared.biped().locked)
    key += "|" + l.name + "=" + std::to_string(l.value);
  if (!gl_ || key == scene_urdf_) return;
  try {
    std::vector<std::string> warnings;
    gl_->setScene(RobotScene::load(prepared.model(), &warnings));
    scene_urdf_ = key;
    ghost_stale_ = reference_.has_value();
    if (warnings.empty()) {
      gl_message_->hide();
    } else {
      gl_message_->setText(
          tr("%n visual mesh(es) could not be read; drawn as inertia-equivalent boxes: %1", "",
             static_cast<int>(warnings.size()))
              .arg(QString::fromStdString(warnings.front())));
      gl_message_->show();
    }
  } catch (const std::exception& e) {
    scene_urdf_.clear();
    gl_message_->setText(tr("Cannot draw the robot: %1").arg(QString::fromStdString(e.what())));
    gl_message_->show();
    throw;
  }
}

double ResultViews::halfStepTime(double t) const {
  const double Ts = view_.step_duration_s;
  if (!(Ts > 0) || !std::isfinite(t)) return t;
  if (t <= 0) return 0;
  const double r = std::fmod(t, Ts);
  return (r == 0 && t > 0) ? Ts : r;
}

void ResultViews::setResult(const GaitViewData& view) {
  view_ = view;
  summary_->setHtml(summaryHtml());
  rebuildCharts();
}

void ResultViews::clearResult() {
  view_ = GaitViewData{};
  stale_note_.clear();
  summary_->setHtml(noResultHtml());
  rebuildCharts();
}

bool ResultViews::setReference(const GaitViewData& reference, const QString& label,
                               const std::string& reference_urdf) {
  if (reference.empty()) return false;
  reference_ = reference;
  reference_label_ = label;
  reference_urdf_ = reference_urdf;
  ghost_stale_ = true;
  applyReference();
  if (!view_.empty()) summary_->setHtml(summaryHtml());
  return true;
}

void ResultViews::clearReference() {
  if (!reference_) return;
  reference_.reset();
  reference_label_.clear();
  reference_urdf_.clear();
  ghost_stale_ = false;
  if (gl_) gl_->setReferenceGait(GaitViewData{});
  rebuildCharts();  // the overlays go with the charts
  if (!view_.empty()) summary_->setHtml(summaryHtml());
}

void ResultViews::applyReference() {
  if (!reference_ || view_.empty()) return;
  for (JointChart* c : joint_charts_) {
    if (c) c->setReference(*reference_);
  }
  for (const auto& row : per_joint_charts_) {
    for (JointChart* c : row) {
      if (c) c->setReference(*reference_);
    }
  }
  if (force_) force_->setReference(*reference_);
  // The ghost copies the scene: only when the reference or the scene changed, and only over
  // the reference's own URDF (another robot with the same joint names is not drawn as this one).
  if (gl_ && ghost_stale_) {
    const bool same_robot = reference_urdf_.empty() ||
                            scene_urdf_.rfind(reference_urdf_ + "|", 0) == 0 ||
                            scene_urdf_ == reference_urdf_;
    gl_->setReferenceGait(same_robot ? *reference_ : GaitViewData{});
    ghost_stale_ = false;
  }
}

QString ResultViews::peaksTableHtml(const GaitViewData& a, const GaitViewData* r) {
  auto num = [](double x, int digits) {
    return std::isfinite(x) ? QString::number(x, 'f', digits) : QStringLiteral("—");
  };
  auto peak = [](const std::vector<Vector12d>& v, int i) {
    double m = 0.0;
    for (const Vector12d& x : v) m = std::max(m, std::abs(x(i)));
    return m;
  };
  auto ofLimit = [&](double value, double limit, const QString& unit) {
    QString s = num(value, 2) + " " + unit;
    if (std::isfinite(limit) && limit > 0 && limit < 1e6)
      s += QStringLiteral(" (%1 %)").arg(100.0 * value / limit, 0, 'f', 0);
    return s;
  };
  if (!r) {
    // Without a reference: the 12 joints as two halves side by side (stance leg | swing leg
    // in chain order), half the height.
    auto half = [&](int from) {
      QString t = QStringLiteral(
                      "<table cellspacing=2 cellpadding=1><tr><th align=left>%1</th>"
                      "<th>max |Γ|</th><th>max |q̇|</th></tr>")
                      .arg(tr("joint"));
      for (int i = from; i < from + 6; ++i) {
        t += QStringLiteral("<tr><td>%1</td><td align=right>%2</td><td align=right>%3</td></tr>")
                 .arg(QString::fromStdString(a.joint_names[static_cast<std::size_t>(i)])
                          .toHtmlEscaped(),
                      ofLimit(peak(a.torque_Nm, i), a.limits.effort_Nm(i), "N m"),
                      ofLimit(peak(a.qd_radps, i), a.limits.velocity_radps(i), "rad/s"));
      }
      return t + "</table>";
    };
    return QStringLiteral(
               "<table><tr><td valign=top>%1</td><td width=24></td>"
               "<td valign=top>%2</td></tr></table>")
        .arg(half(0), half(6));
  }
  QString html = QStringLiteral("<table cellspacing=2 cellpadding=2><tr><th align=left>%1</th>")
                     .arg(tr("joint"));
  html += r ? tr("<th>max |Γ| shown</th><th>reference</th><th>max |q̇| shown</th>"
                 "<th>reference</th></tr>")
            : tr("<th>max |Γ|</th><th>max |q̇|</th></tr>");
  for (int i = 0; i < 12; ++i) {
    const std::string& name = a.joint_names[static_cast<std::size_t>(i)];
    html += QStringLiteral("<tr><td>%1</td><td align=right>%2</td>")
                .arg(QString::fromStdString(name).toHtmlEscaped(),
                     ofLimit(peak(a.torque_Nm, i), a.limits.effort_Nm(i), "N m"));
    int j = -1;
    if (r) {
      for (int k = 0; k < 12; ++k) {
        if (r->joint_names[static_cast<std::size_t>(k)] == name) j = k;
      }
      html += QStringLiteral("<td align=right>%1</td>")
                  .arg(j < 0 ? tr("not in it")
                             : ofLimit(peak(r->torque_Nm, j), r->limits.effort_Nm(j), "N m"));
    }
    html += QStringLiteral("<td align=right>%1</td>")
                .arg(ofLimit(peak(a.qd_radps, i), a.limits.velocity_radps(i), "rad/s"));
    if (r) {
      html += QStringLiteral("<td align=right>%1</td>")
                  .arg(j < 0 ? tr("not in it")
                             : ofLimit(peak(r->qd_radps, j), r->limits.velocity_radps(j), "rad/s"));
    }
    html += "</tr>";
  }
  html += "</table>";
  return html;
}

QString ResultViews::comparisonHtml() const {
  if (!reference_ || view_.empty()) return {};
  const GaitViewData& a = view_;
  const GaitViewData& r = *reference_;
  auto num = [](double x, int digits, char f = 'f') {
    return std::isfinite(x) ? QString::number(x, f, digits) : QStringLiteral("—");
  };
  auto row = [&](const QString& what, double now, double ref, int digits, const QString& unit,
                 char f = 'f', double scale = 1.0) {
    const double d = now - ref;
    QString delta = num(scale * d, digits, f);
    if (std::isfinite(d) && d > 0) delta.prepend('+');
    if (std::isfinite(d) && std::abs(ref) > 0 && f != 'e')
      delta += QStringLiteral(" (%1%2 %)")
                   .arg(d > 0 ? "+" : "")
                   .arg(100.0 * d / std::abs(ref), 0, 'f', 1);
    return QStringLiteral(
               "<tr><td>%1</td><td align=right>%2</td><td align=right>%3</td>"
               "<td align=right>%4</td><td>%5</td></tr>")
        .arg(what, num(scale * now, digits, f), num(scale * ref, digits, f), delta, unit);
  };
  QString html = tr("<p><b>Against the reference</b>, %1 (dash-dot in the charts):</p>")
                     .arg(reference_label_.toHtmlEscaped());
  html += QStringLiteral(
              "<table cellspacing=3><tr><th></th><th>%1</th><th>%2</th><th>Δ</th>"
              "<th></th></tr>")
              .arg(tr("shown"), tr("reference"));
  html += row(tr("cost J_Γ"), a.cost_J, r.cost_J, 4, QStringLiteral("N² m s"), 'g');
  html += row(tr("half-step length d"), a.half_step_length_m, r.half_step_length_m, 1,
              QStringLiteral("mm"), 'f', 1000.0);
  html += row(tr("speed"), a.speed_mps, r.speed_mps, 4, QStringLiteral("m/s"));
  html += row(tr("T_s"), a.step_duration_s, r.step_duration_s, 3, QStringLiteral("s"));
  html += row(tr("max violation"), a.max_violation, r.max_violation, 1, QString(), 'e');
  html += row(tr("smallest CoP margin"), a.min_cop_margin_m, r.min_cop_margin_m, 1,
              QStringLiteral("mm"), 'f', 1000.0);
  html += row(tr("impact impulse (vertical)"), a.impulse_z_N_s, r.impulse_z_N_s, 4,
              QStringLiteral("N s"));
  html += row(tr("joint work per metre"), a.energy.positive_work_per_m_J_per_m,
              r.energy.positive_work_per_m_J_per_m, 3, QStringLiteral("J/m"));
  if (std::isfinite(a.energy.cost_of_transport) || std::isfinite(r.energy.cost_of_transport))
    html += row(tr("cost of transport (electrical)"), a.energy.cost_of_transport,
                r.energy.cost_of_transport, 3, QString());
  html += "</table>";
  if (a.stance_sole != r.stance_sole) {
    html += tr("<p style=\"color:#a04a00\">The reference stands on %1, the shown run on %2: "
               "joints are matched by name, so a stance joint is compared with a swing "
               "one.</p>")
                .arg(QString::fromStdString(r.stance_sole), QString::fromStdString(a.stance_sole));
  }
  html += tr("<p>Peaks per joint against their limits (%):</p>");
  html += peaksTableHtml(a, &r);
  return html;
}

void ResultViews::setStaleNote(const QString& note) {
  if (note == stale_note_) return;
  stale_note_ = note;
  if (!view_.empty()) summary_->setHtml(summaryHtml());
  applyStaleNote();
}

void ResultViews::applyStaleNote() {
  // Each chart keeps its own title; a stale result adds a short mark after it (the banner
  // above the views and the summary say why).
  for (QChartView* v : timeChartViews()) {
    QChart* c = v ? v->chart() : nullptr;
    if (!c) continue;
    QVariant base = c->property("gsBaseTitle");
    if (!base.isValid()) {
      base = c->title();
      c->setProperty("gsBaseTitle", base);
    }
    const QString title = base.toString();
    if (stale_note_.isEmpty() || view_.empty() || title.isEmpty()) {
      c->setTitle(title);
    } else {
      c->setTitle(title.toHtmlEscaped() +
                  QStringLiteral("&nbsp;&nbsp;<span style=\"color:#a04a00\">⚠ %1</span>")
                      .arg(tr("stale: not the editor's study")));
    }
  }
}

QString ResultViews::noResultHtml() {
  return tr("<p>No result yet: press <b>Optimise</b> (Ctrl+R).</p>");
}

void ResultViews::rebuildCharts() {
  // The per-joint charts are built again when their tab is shown (now, if it is); the old
  // ones go (only when there are any: not 36 empty charts for every result).
  if (per_joint_built_) {
    for (int i = 0; i < 12; ++i) {
      for (int k = 0; k < 3; ++k) {
        per_joint_charts_[i][k] = nullptr;
        replaceChart(per_joint_views_[i][k], new QChart);
      }
    }
  }
  per_joint_built_ = false;
  if (view_.empty()) {  // nothing evaluated: no stale charts of an earlier result
    for (int i = 0; i < 3; ++i) {
      joint_charts_[i] = nullptr;
      replaceChart(joint_views_[i], new QChart);
    }
    force_ = nullptr;
    friction_ = nullptr;
    replaceChart(force_view_, new QChart);
    replaceChart(friction_view_, new QChart);
    cop_->setData(view_);
    if (gl_) gl_->setGait(view_);  // the robot stands still
    if (gl_ && reference_) {       // and no ghost walks beside it
      gl_->setReferenceGait(GaitViewData{});
      ghost_stale_ = true;
    }
    const QSignalBlocker block(joint_list_);
    joint_list_->clear();
    for (QWidget* row : per_joint_rows_) row->hide();
    return;
  }
  const JointQuantity q[3] = {JointQuantity::Position, JointQuantity::Velocity,
                              JointQuantity::Torque};
  for (int i = 0; i < 3; ++i) {
    joint_charts_[i] = new JointChart(view_, q[i]);
    joint_charts_[i]->setJointsShown(shown_);
    joint_charts_[i]->legend()->hide();  // the checklist beside the charts is their legend
    // Three charts stacked in one tab: thin margins, and "t (s)" only under the last one, so
    // each plot keeps the height its tick labels need (Qt Charts elides them to "…" when a
    // chart is squeezed).
    joint_charts_[i]->setMargins(QMargins(4, 0, 4, 0));
    joint_charts_[i]->layout()->setContentsMargins(0, 0, 0, 0);
    if (i < 2) joint_charts_[i]->timeAxis()->setTitleVisible(false);
    replaceChart(joint_views_[i], joint_charts_[i]);
  }
  force_ = new GroundForceChart(view_);
  replaceChart(force_view_, force_);
  friction_ = new FrictionChart(view_);
  replaceChart(friction_view_, friction_);
  cop_->setData(view_);
  applyReference();
  applyStaleNote();
  if (gl_ && gl_->scene()) {
    try {
      gl_->setGait(view_);
    } catch (const std::exception& e) {
      gl_message_->setText(tr("Cannot play this gait: %1").arg(QString::fromStdString(e.what())));
      gl_message_->show();
    }
  }
  // The checklist, with each joint's colour.
  const QSignalBlocker block(joint_list_);
  joint_list_->clear();
  for (int i = 0; i < 12; ++i) {
    auto* item = new QListWidgetItem(
        QString::fromStdString(view_.joint_names[static_cast<std::size_t>(i)]), joint_list_);
    item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
    item->setCheckState(shown_[static_cast<std::size_t>(i)] ? Qt::Checked : Qt::Unchecked);
    QPixmap swatch(12, 12);
    swatch.fill(joint_charts_[0]->jointSeries(i)->color());
    item->setIcon(QIcon(swatch));
    QStringList use;
    for (const auto& [q, what] :
         {std::pair{JointQuantity::Position, tr("q")}, std::pair{JointQuantity::Velocity, tr("q̇")},
          std::pair{JointQuantity::Torque, tr("Γ")}}) {
      const QString u = JointChart::limitUse(view_, q, i);
      if (!u.isEmpty()) use << what + ": " + u;
    }
    item->setToolTip(use.join('\n'));
  }
  if (currentWidget() == per_joint_) buildPerJoint();
  setTime(time_s_);
}

std::vector<std::pair<QString, std::bitset<12>>> ResultViews::jointChoices(int row) const {
  std::vector<std::pair<QString, std::bitset<12>>> out;
  if (row < 0 || row >= 12 || view_.joint_names.size() < 12) return out;
  const auto r = static_cast<std::size_t>(row), mirror = 11 - r;
  const QString name = QString::fromStdString(view_.joint_names[r]);
  out.emplace_back(tr("Only %1").arg(name), std::bitset<12>().set(r));
  out.emplace_back(tr("%1 and %2").arg(name, QString::fromStdString(view_.joint_names[mirror])),
                   std::bitset<12>().set(r).set(mirror));
  out.emplace_back(tr("The stance leg"), std::bitset<12>(0x03f));
  out.emplace_back(tr("The swing leg"), std::bitset<12>(0xfc0));
  out.emplace_back(tr("All joints"), std::bitset<12>().set());
  return out;
}

void ResultViews::setJointsShown(std::bitset<12> shown) {
  shown_ = shown;
  for (JointChart* c : joint_charts_) {
    if (c) c->setJointsShown(shown);
  }
  for (int i = 0; i < 12; ++i)
    per_joint_rows_[i]->setVisible(!view_.empty() && shown[static_cast<std::size_t>(i)]);
  const QSignalBlocker block(joint_list_);
  for (int i = 0; i < joint_list_->count() && i < 12; ++i) {
    joint_list_->item(i)->setCheckState(shown[static_cast<std::size_t>(i)] ? Qt::Checked
                                                                           : Qt::Unchecked);
  }
}

void ResultViews::setTime(double t_s) {
  const bool changed = t_s != time_s_;
  time_s_ = t_s;
  const double local = halfStepTime(t_s);
  for (JointChart* c : joint_charts_) {
    if (c) c->setCursorTime(local);
  }
  for (const auto& row : per_joint_charts_) {
    for (JointChart* c : row) {
      if (c) c->setCursorTime(local);
    }
  }
  if (force_) force_->setCursorTime(local);
  if (friction_) friction_->setCursorTime(local);
  cop_->setCursorTime(local);
  if (gl_ && gl_->time_s() != t_s) gl_->setTime(t_s);
  if (changed) Q_EMIT timeChanged(t_s);
}

QString ResultViews::summaryHtml() const {
  const GaitViewData& v = view_;
  if (v.empty()) return {};
  auto row = [](const QString& k, const QString& val) {
    return QStringLiteral("<tr><td>%1</td><td><b>%2</b></td></tr>").arg(k, val);
  };
  QString html;
  if (!stale_note_.isEmpty())
    html += QStringLiteral("<p style=\"color:#a04a00\"><b>⚠ %1</b></p>")
                .arg(stale_note_.toHtmlEscaped());
  html += tr("<h3>%1 — %2</h3>")
              .arg(QString::fromStdString(v.model_name), QString::fromStdString(v.status));
  html += "<table cellspacing=4>";
  html += row(tr("cost J_Γ = (1/d) ∫ΓᵀΓ dt"), QString::number(v.cost_J, 'g', 7) + " N² m s");
  html += row(tr("half-step length d"), QString::number(v.half_step_length_m, 'f', 4) + " m");
  html += row(tr("speed d / T_s"), QString::number(v.speed_mps, 'f', 4) + " m/s");
  html += row(tr("T_s"), QString::number(v.step_duration_s, 'g', 6) + " s");
  html += row(tr("max constraint violation"), QString::number(v.max_violation, 'e', 2));
  html += row(tr("smallest CoP margin to the sole edges"),
              std::isfinite(v.min_cop_margin_m)
                  ? QString::number(1000 * v.min_cop_margin_m, 'f', 1) + " mm"
                  : tr("foot unloaded"));
  html += row(tr("weight m g"), QString::number(v.weight_N, 'f', 2) + " N");
  html += row(tr("joint work (positive) per metre"), energyText(v.energy, false));
  html += row(tr("electrical energy per metre"), energyText(v.energy, true));
  html += row(tr("solver iterations / evaluations"),
              QStringLiteral("%1 / %2").arg(v.iterations).arg(v.evaluations));
  html += row(tr("wall time"), QString::number(v.wall_time_s, 'f', 2) + " s");
  html += "</table>";
  html += comparisonHtml();  // with a pinned reference: read at once, before the details
  html += tr("<p>%1</p>").arg(QString::fromStdString(v.message).toHtmlEscaped());
  // What limits it: one line per family and joint, the violated ones first and in red; a
  // click on a line moves the time cursor to where it is worst.
  html += tr("<p><b>What limits it</b> (%1 constraint rows at or beyond their bound, by family "
             "and joint; click a line to see where):</p>")
              .arg(v.active_constraints.size());
  html += "<table cellspacing=2>";
  for (std::size_t i = 0; i < v.what_limits.size(); ++i) {
    const GaitViewData::Limit& l = v.what_limits[i];
    QString text = QString::fromStdString(l.text).toHtmlEscaped();
    if (std::isfinite(l.time_s))
      text = QStringLiteral("<a href=\"limit:%1\">%2</a>").arg(i).arg(text);
    html += l.violated ? QStringLiteral("<tr><td style=\"color:#b3261e\">✗ %1</td></tr>").arg(text)
                       : QStringLiteral("<tr><td>%1</td></tr>").arg(text);
  }
  html += "</table>";
  return html;
}

QStringList ResultViews::chartNames() {
  return {"joint-angles", "joint-velocities", "joint-torques",
          "ground-force", "friction-ratio",   "cop"};
}

QStringList ResultViews::exportCharts(const QString& dir, const QString& format) const {
  // Fresh charts from a copy of the result, with the joints and the cursor as shown: the
  // renderer flushes posted events, and a run ending then replaces the live charts.
  const GaitViewData v = view_;
  const std::optional<GaitViewData> reference = reference_;
  const std::bitset<12> shown = shown_;
  const double cursor = cop_->cursorTime_s();
  if (v.empty()) throw std::runtime_error("there is no result to export");
  const ExportFormat f = formatFromName(format);
  const QStringList names = chartNames();
  std::vector<std::pair<std::string, std::string>> files;
  QStringList paths;
  auto add = [&](const QString& name, const QByteArray& bytes) {
    const QString p = QDir(dir).filePath(name + fileSuffix(f));
    files.push_back({p.toStdString(), toStd(bytes)});
    paths << p;
  };
  auto chart = [&](const QString& name, TimeChart& c) {
    c.setCursorTime(cursor);
    if (!stale_note_.isEmpty())  // as the live charts say it
      c.setTitle(c.title() + tr(" — ⚠ stale: not the editor's study"));
    ExportOptions o;
    o.title = c.title();
    add(name, renderChart(c, f, o));
  };
  const JointQuantity q[3] = {JointQuantity::Position, JointQuantity::Velocity,
                              JointQuantity::Torque};
  for (int i = 0; i < 3; ++i) {
    JointChart c(v, q[i]);
    if (reference) c.setReference(*reference);  // as shown: with the pinned run's overlay
    c.setJointsShown(shown);
    chart(names[i], c);
  }
  GroundForceChart force(v);
  if (reference) force.setReference(*reference);
  chart(names[3], force);
  FrictionChart friction(v);
  chart(names[4], friction);
  ExportOptions cop;
  cop.size_px = QSize(520, 720);
  cop.title = tr("Centre of pressure");
  add(names[5], renderCopView(v, cursor, f, cop));
  if (!QFileInfo(dir).isDir()) throw std::runtime_error(dir.toStdString() + ": no such folder");
  writeFilesAtomically(files);  // all or nothing; throws naming the path
  return paths;
}

QString ResultViews::overridesInWords(const Study& s) {
  // Joints with the same overrides are one item: "all 12 leg joints: velocity 4 rad/s",
  // "r_knee, l_knee: effort 2 N m".
  auto fmt = [](double x) { return QString::number(x, 'g', 4); };
  std::vector<std::pair<QString, QStringList>> groups;  // (what, joints), in key order
  for (const auto& [joint, o] : s.joints) {
    QStringList parts;
    if (o.lower_rad) parts << QObject::tr("lower %1 rad").arg(fmt(*o.lower_rad));
    if (o.upper_rad) parts << QObject::tr("upper %1 rad").arg(fmt(*o.upper_rad));
    if (o.velocity_radps) parts << QObject::tr("velocity %1 rad/s").arg(fmt(*o.velocity_radps));
    if (o.effort_Nm) parts << QObject::tr("effort %1 N m").arg(fmt(*o.effort_Nm));
    if (parts.isEmpty()) continue;
    const QString what = parts.join(", ");
    auto it =
        std::find_if(groups.begin(), groups.end(), [&](const auto& g) { return g.first == what; });
    if (it == groups.end()) {
      groups.emplace_back(what, QStringList{QString::fromStdString(joint)});
    } else {
      it->second << QString::fromStdString(joint);
    }
  }
  if (groups.empty()) return QObject::tr("none (the URDF's limits)");
  QStringList items;
  for (const auto& [what, joints] : groups) {
    items
        << (joints.size() == 12 ? QObject::tr("all 12 leg joints: %1").arg(what)
            : joints.size() > 4
                ? QObject::tr("%1 joints (%2): %3").arg(joints.size()).arg(joints.join(", "), what)
                : QStringLiteral("%1: %2").arg(joints.join(", "), what));
  }
  return items.join("; ");
}

bool ResultViews::isShownResult(const GaitViewData& v) const {
  return !view_.empty() && v.cost_J == view_.cost_J && v.t_s == view_.t_s &&
         v.q_rad.size() == view_.q_rad.size() && v.model_name == view_.model_name &&
         (v.q_rad.empty() || v.q_rad.back() == view_.q_rad.back());
}

QString ResultViews::reportHtml(const PreparedStudy& prepared, const GaitViewData& v) const {
  const bool shown = isShownResult(v);
  const Study& s = prepared.study();
  auto fmt = [](double x, int d = 4) { return QString::number(x, 'g', d); };
  auto row = [](const QString& k, const QString& val) {
    return QStringLiteral("<tr><td>%1</td><td><b>%2</b></td></tr>").arg(k, val);
  };
  QString html;
  html += tr("<p style=\"font-size:13pt\"><b>GaitStudio — %1</b>, %2</p>")
              .arg(QString::fromStdString(v.model_name).toHtmlEscaped(),
                   QString::fromStdString(v.status));
  if (!stale_note_.isEmpty() && shown)
    html += QStringLiteral("<p style=\"color:#a04a00\"><b>⚠ %1</b></p>")
                .arg(stale_note_.toHtmlEscaped());
  // The study (left) and the result (right).
  QString inputs = "<table cellspacing=1>";
  inputs += row(
      tr("Model"),
      tr("%1 (%2 kg), stance on %3")
          .arg(QFileInfo(QString::fromStdString(prepared.urdfPath())).fileName().toHtmlEscaped(),
               fmt(prepared.chain().totalMass_kg()), QString::fromStdString(s.stance_sole)));
  inputs += row(tr("Timing"), tr("T_s %1 s, n %2, %3 samples")
                                  .arg(fmt(s.problem.timing.step_duration_s))
                                  .arg(s.problem.timing.segments)
                                  .arg(s.problem.timing.samples));
  inputs += row(tr("Speed"), s.problem.imposed_speed_mps > 0
                                 ? tr("imposed %1 m/s").arg(fmt(s.problem.imposed_speed_mps))
                                 : tr("free"));
  inputs += row(tr("Contact"), tr("μ %1, sole %2 × %3 m")
                                   .arg(fmt(s.problem.contact.friction_coefficient),
                                        fmt(s.problem.contact.sole_length_m),
                                        fmt(s.problem.contact.sole_width_m)));
  inputs += row(tr("Geometry"), tr("hip–ankle ≤ %1 m, lateral gap %2 m, clearance %3 m, "
                                   "F_z ≥ %4 N")
                                    .arg(fmt(s.problem.geometry.max_hip_ankle_distance_m),
                                         fmt(s.problem.geometry.min_lateral_gap_m),
                                         fmt(s.problem.geometry.swing_clearance_m),
                                         fmt(s.problem.geometry.min_normal_force_N)));
  inputs += row(tr("Solver"),
                tr("%1, ≤ %2 evaluations, ftol_rel %3, xtol_rel %4, feasibility %5")
                        .arg(s.solver.algorithm == SolverAlgorithm::Slsqp ? tr("SLSQP (NLopt)")
                                                                          : tr("SQP (GaitStudio)"))
                        .arg(s.solver.max_evaluations)
                        .arg(fmt(s.solver.ftol_rel), fmt(s.solver.xtol_rel),
                             fmt(s.solver.feasibility_tolerance)) +
                    (s.solver.algorithm == SolverAlgorithm::Slsqp && s.solver.subproblem_rows > 0
                         ? tr(", %1 subproblem rows").arg(s.solver.subproblem_rows)
                         : QString()));
  inputs += row(tr("Limit overrides"), overridesInWords(s).toHtmlEscaped());
  inputs += "</table>";
  QString figures = "<table cellspacing=1>";
  figures += row(tr("cost J_Γ"), fmt(v.cost_J, 7) + " N² m s");
  figures += row(tr("half step d"), QString::number(v.half_step_length_m, 'f', 4) + " m");
  figures += row(tr("speed d / T_s"), QString::number(v.speed_mps, 'f', 4) + " m/s");
  figures += row(tr("max violation"), QString::number(v.max_violation, 'e', 1));
  figures += row(tr("smallest CoP margin"),
                 std::isfinite(v.min_cop_margin_m)
                     ? QString::number(1000 * v.min_cop_margin_m, 'f', 1) + " mm"
                     : tr("foot unloaded"));
  figures += row(tr("impact impulse"), QString::number(v.impulse_z_N_s, 'f', 4) + " N s");
  figures += row(tr("joint work"), energyText(v.energy, false));
  figures += row(tr("electrical energy"), energyText(v.energy, true));
  figures +=
      row(tr("iterations, time"), tr("%1, %2 s").arg(v.iterations).arg(v.wall_time_s, 0, 'f', 2));
  figures += "</table>";
  html += QStringLiteral(
              "<table width=\"100%\"><tr><td width=\"62%\" valign=top>%1</td>"
              "<td valign=top>%2</td></tr></table>")
              .arg(inputs, figures);
  // What limits it: the first lines of the summary's list (the rest are in result.json).
  constexpr std::size_t kReportLimits = 10;
  html += tr("<p><b>What limits it</b> (%1 constraint rows at or beyond their bound, by "
             "family and joint, most severe first):</p><table cellspacing=0>")
              .arg(v.active_constraints.size());
  for (std::size_t i = 0; i < v.what_limits.size() && i < kReportLimits; ++i) {
    const GaitViewData::Limit& l = v.what_limits[i];
    html += l.violated ? QStringLiteral("<tr><td style=\"color:#b3261e\">✗ %1</td></tr>")
                             .arg(QString::fromStdString(l.text).toHtmlEscaped())
                       : QStringLiteral("<tr><td>%1</td></tr>")
                             .arg(QString::fromStdString(l.text).toHtmlEscaped());
  }
  if (v.what_limits.size() > kReportLimits)
    html += tr("<tr><td>… and %1 more (result.json, solution.limits)</td></tr>")
                .arg(v.what_limits.size() - kReportLimits);
  html += "</table>";
  if (reference_ && shown) {
    html += comparisonHtml();  // its figures, then the peaks of both runs
  } else {
    html +=
        tr("<p><b>Peaks against the limits</b> (max over the half step; %: of the "
           "limit):</p>");
    html += peaksTableHtml(v, nullptr);
  }

  return html;
}

void ResultViews::exportReport(const QString& path, const PreparedStudy& prepared,
                               const GaitViewData& v) const {
  if (v.empty()) throw std::runtime_error("there is no result to report");
  // Two A4 pages, filled top to bottom: the inputs, the figures, what limits the gait and the
  // peaks against the limits (and the comparison with a pinned reference); then the joint
  // angles, velocities and torques at full width, the ground force beside the CoP. Charts are
  // drawn as vectors at a scale that gives their text the size of the report's (≈ 7 pt).
  QBuffer buffer;
  buffer.open(QIODevice::WriteOnly);
  {
    QPdfWriter pdf(&buffer);
    pdf.setPageSize(QPageSize(QPageSize::A4));
    pdf.setPageMargins(QMarginsF(12, 11, 12, 11), QPageLayout::Millimeter);
    constexpr int kDpi = 144;
    pdf.setResolution(kDpi);
    pdf.setTitle(
        tr("GaitStudio report: %1")
            .arg(QFileInfo(QString::fromStdString(prepared.study().urdf_path)).fileName()));
    pdf.setCreator("GaitStudio");
    QPainter p;
    if (!p.begin(&pdf)) throw std::runtime_error(path.toStdString() + ": cannot start the PDF");
    const QRectF page(QPointF(0, 0), QSizeF(pdf.width(), pdf.height()));
    const double mm = kDpi / 25.4;        // device pixels per millimetre
    const bool shown = isShownResult(v);  // the views' result (MainWindow passes a copy)
    const QString html = reportHtml(prepared, v);
    QTextDocument doc;
    // Laid out for the PDF's resolution, so that 8 pt prints as 8 pt (with the screen's
    // 96 dpi layout, text on the 144 dpi page came out at two thirds of its size).
    doc.documentLayout()->setPaintDevice(&pdf);
    doc.setDefaultFont(QFont("DejaVu Sans", 8));
    doc.setDocumentMargin(0);
    doc.setTextWidth(page.width());
    doc.setHtml(html);
    int page_number = 1;
    auto footer = [&] {
      p.save();
      p.setFont(QFont("DejaVu Sans", 6));
      p.setPen(QColor("#666666"));
      p.drawText(QRectF(0, page.height() - 4 * mm, page.width(), 4 * mm),
                 Qt::AlignRight | Qt::AlignBottom,
                 tr("GaitStudio report · %1 · %2 · page %3")
                     .arg(QFileInfo(QString::fromStdString(prepared.urdfPath())).fileName(),
                          QDateTime::currentDateTime().toString(QStringLiteral("yyyy-MM-dd HH:mm")))
                     .arg(page_number));
      p.restore();
    };
    const double bottom = page.height() - 5 * mm;  // above the footer
    double y = 0;
    {
      p.save();
      const double h = std::min(doc.size().height(), bottom);
      doc.drawContents(&p, QRectF(0, 0, page.width(), h));
      p.restore();
      y = h + 3 * mm;
    }
    // The charts, each in a cell of the page: laid out at the cell's size divided by `scale`
    // (logical px), then scaled into the cell, so that their text prints at about the
    // report's 7–8 pt and a 12-joint legend fits beside the plot.
    const double scale = 1.15;
    auto draw = [&](const QByteArray& svg, const QRectF& cell) {
      QSvgRenderer r(svg);
      QSizeF sz = r.defaultSize();
      sz.scale(cell.size(), Qt::KeepAspectRatio);
      r.render(&p, QRectF(cell.center() - QPointF(sz.width() / 2, sz.height() / 2), sz));
    };
    auto logical = [&](const QSizeF& cell) {
      return QSize(static_cast<int>(cell.width() / scale), static_cast<int>(cell.height() / scale));
    };
    auto place = [&](double height) {
      if (y + height > bottom) {
        footer();
        pdf.newPage();
        ++page_number;
        y = 0;
      }
      const double top = y;
      y += height + 2 * mm;
      return top;
    };
    const double joint_h = 66 * mm;
    const JointQuantity quantities[3] = {JointQuantity::Position, JointQuantity::Velocity,
                                         JointQuantity::Torque};
    for (const JointQuantity q : quantities) {
      JointChart chart(v, q);
      if (reference_ && shown) chart.setReference(*reference_);
      const double top = place(joint_h);
      ExportOptions o;
      o.size_px = logical(QSizeF(page.width(), joint_h));
      draw(renderChart(chart, ExportFormat::Svg, o), QRectF(0, top, page.width(), joint_h));
    }
    {
      FrictionChart friction(v);
      const double friction_h = 56 * mm;
      const double top = place(friction_h);
      ExportOptions o;
      o.size_px = logical(QSizeF(page.width(), friction_h));
      draw(renderChart(friction, ExportFormat::Svg, o), QRectF(0, top, page.width(), friction_h));
    }
    // The ground force beside the CoP, filling what is left of the page (within limits).
    const double last_h = std::clamp(bottom - y - 2 * mm, 62 * mm, 130 * mm);
    const double top = place(last_h);
    GroundForceChart force(v);
    if (reference_ && shown) force.setReference(*reference_);
    ExportOptions fo;
    const QSizeF force_cell(page.width() * 0.56, last_h);
    fo.size_px = logical(force_cell);
    draw(renderChart(force, ExportFormat::Svg, fo), QRectF(QPointF(0, top), force_cell));
    ExportOptions co;
    const QSizeF cop_cell(page.width() * 0.44 - 2 * mm, last_h);
    co.size_px = logical(cop_cell);
    draw(renderCopView(v, std::numeric_limits<double>::quiet_NaN(), ExportFormat::Svg, co),
         QRectF(QPointF(page.width() * 0.56 + 2 * mm, top), cop_cell));
    footer();
    p.end();
  }
  writeFileAtomically(path.toStdString(), toStd(buffer.data()));  // throws naming the path
}

}  // namespace gs::ui
