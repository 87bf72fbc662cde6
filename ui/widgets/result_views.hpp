#pragma once
// The result views in the main window's centre: a summary of the solve, the joint curves, the
// ground reaction, the CoP in the sole and the 3D playback, sharing one playback time.

#include <QStringList>
#include <QTabWidget>

#include "ui/core/gait_view_data.hpp"

class QTextBrowser;

namespace gs {
class PreparedStudy;
}

namespace gs::ui {

class ResultViews : public QTabWidget {
  Q_OBJECT
 public:
  explicit ResultViews(QWidget* parent = nullptr);
  void setResult(const GaitViewData& view);
  const GaitViewData& result() const { return view_; }
  /// The summary as HTML (also the report's text).
  QString summaryHtml() const;
  QTextBrowser* summary() const { return summary_; }
  /// Writes every chart into `dir` as <name>.<format> (png, svg, pdf), all or nothing;
  /// returns the files written. Throws naming the path on failure.
  QStringList exportCharts(const QString& dir, const QString& format) const;
  /// A one-page PDF report. Throws naming the path on failure.
  void exportReport(const QString& path, const PreparedStudy& prepared, const GaitViewData& view) const;

 private:
  GaitViewData view_;
  QTextBrowser* summary_ = nullptr;
};

}  // namespace gs::ui
