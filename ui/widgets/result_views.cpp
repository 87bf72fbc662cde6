#include "ui/widgets/result_views.hpp"

#include <QTextBrowser>

#include <cmath>
#include <stdexcept>

#include "run/prepared_study.hpp"

namespace gs::ui {

ResultViews::ResultViews(QWidget* parent) : QTabWidget(parent) {
  setObjectName("ResultViews");
  summary_ = new QTextBrowser(this);
  summary_->setObjectName("summary");
  summary_->setHtml(tr("<p>No result yet: press <b>Optimise</b> (Ctrl+R).</p>"));
  addTab(summary_, tr("Summary"));
}

void ResultViews::setResult(const GaitViewData& view) {
  view_ = view;
  summary_->setHtml(summaryHtml());
}

QString ResultViews::summaryHtml() const {
  const GaitViewData& v = view_;
  if (v.empty()) return {};
  auto row = [](const QString& k, const QString& val) { return QStringLiteral("<tr><td>%1</td><td><b>%2</b></td></tr>").arg(k, val); };
  QString html = tr("<h3>%1 — %2</h3>").arg(QString::fromStdString(v.model_name), QString::fromStdString(v.status));
  html += "<table cellspacing=4>";
  html += row(tr("cost J_Γ = (1/d) ∫ΓᵀΓ dt"), QString::number(v.cost_J, 'g', 7) + " N² m s");
  html += row(tr("half-step length d"), QString::number(v.half_step_length_m, 'f', 4) + " m");
  html += row(tr("speed d / T_s"), QString::number(v.speed_mps, 'f', 4) + " m/s");
  html += row(tr("T_s"), QString::number(v.step_duration_s, 'g', 6) + " s");
  html += row(tr("max constraint violation"), QString::number(v.max_violation, 'e', 2));
  html += row(tr("smallest CoP margin to the sole edges"),
              std::isfinite(v.min_cop_margin_m) ? QString::number(1000 * v.min_cop_margin_m, 'f', 1) + " mm" : tr("foot unloaded"));
  html += row(tr("weight m g"), QString::number(v.weight_N, 'f', 2) + " N");
  html += row(tr("SLSQP iterations / evaluations"), QStringLiteral("%1 / %2").arg(v.iterations).arg(v.evaluations));
  html += row(tr("wall time"), QString::number(v.wall_time_s, 'f', 2) + " s");
  html += "</table>";
  html += tr("<p>%1</p>").arg(QString::fromStdString(v.message).toHtmlEscaped());
  html += tr("<p><b>Active constraints</b> (%1):<br>").arg(v.active_constraints.size());
  QStringList names;
  for (const std::string& n : v.active_constraints) names << QString::fromStdString(n).toHtmlEscaped();
  html += names.join(", ") + "</p>";
  return html;
}

QStringList ResultViews::exportCharts(const QString& dir, const QString& format) const {
  (void)dir;
  (void)format;
  throw std::runtime_error("chart export is not built yet");
}

void ResultViews::exportReport(const QString& path, const PreparedStudy&, const GaitViewData&) const {
  (void)path;
  throw std::runtime_error("the PDF report is not built yet");
}

}  // namespace gs::ui
