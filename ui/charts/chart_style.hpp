#pragma once
// The look every GaitStudio chart shares (on screen and in files): a bold title 1.25x the
// default size, a white square background, no animation, legend marks drawn like their series.

#include <QtCharts/QChart>
#include <QtCharts/QLegend>

namespace gs::ui {

inline void applyChartStyle(QChart& chart, const QString& title, Qt::Alignment legend_alignment) {
  chart.setTitle(title);
  QFont title_font = chart.titleFont();
  title_font.setPointSizeF(title_font.pointSizeF() * 1.25);
  title_font.setBold(true);
  chart.setTitleFont(title_font);
  chart.setBackgroundBrush(Qt::white);
  chart.setBackgroundRoundness(0);
  chart.setAnimationOptions(QChart::NoAnimation);
  chart.legend()->setAlignment(legend_alignment);
  chart.legend()->setMarkerShape(
      QLegend::MarkerShapeFromSeries);  // lines as lines, hollow markers hollow
}

}  // namespace gs::ui
