#pragma once
// Charts and the CoP view to PNG, SVG or PDF, rendered to memory first and then written
// atomically (engine/io/atomic_file.hpp): a failure never leaves a partial or stray file, and
// throws std::runtime_error naming the path.
//
// Sizes are logical pixels (the layout's size; 96 per inch): an SVG has that size, a PDF a page
// of that size (at 96 dpi), a PNG that size times png_scale device pixels (text stays legible
// at 2x on a report page).

#include <QByteArray>
#include <QPainter>
#include <QSize>
#include <QtCharts/QChart>

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "run/sweep.hpp"
#include "ui/core/gait_view_data.hpp"

namespace gs::ui {

enum class ExportFormat { Png, Svg, Pdf };

struct ExportOptions {
  QSize size_px{960, 600};  ///< logical pixels
  double png_scale = 2.0;   ///< PNG device pixels per logical pixel
  QString title;            ///< SVG/PDF document title
};

/// The format a path's suffix names (.png, .svg, .pdf; any case); throws std::invalid_argument
/// naming the path otherwise.
ExportFormat exportFormatFromPath(const std::string& path);
/// ".png", ".svg", ".pdf".
const char* fileSuffix(ExportFormat format);

/// Paints with `paint(painter, target)` into a file's bytes; throws std::runtime_error if the
/// painter cannot be opened (e.g. an empty size).
using PaintFunction = std::function<void(QPainter& painter, const QRectF& target)>;
QByteArray renderToBytes(const PaintFunction& paint, ExportFormat format,
                         const ExportOptions& options = {});

/// The chart's picture at options.size_px. A chart without a scene is laid out in a scratch one;
/// a chart on show (in a QChartView) is resized for the rendering and given its size back.
QByteArray renderChart(QChart& chart, ExportFormat format, const ExportOptions& options = {});
/// The CoP view's picture (paintCopView) at options.size_px.
QByteArray renderCopView(const GaitViewData& data, double cursor_t_s, ExportFormat format,
                         const ExportOptions& options = {});

/// Renders and writes `path` (format from its suffix). The folder must exist. Throws
/// std::invalid_argument for an unknown suffix, std::runtime_error naming the path when it
/// cannot be written.
void exportChart(QChart& chart, const std::string& path, const ExportOptions& options = {});
void exportCopView(const GaitViewData& data, double cursor_t_s, const std::string& path,
                   const ExportOptions& options = {});

/// The main set for a solved half step, as (path in `dir`, bytes) pairs, PNG and SVG each:
///   plot-joint-angles, plot-joint-velocities, plot-joint-torques, plot-ground-force,
///   plot-friction-ratio, plot-cop (docs/file-formats.md). Writes nothing.
std::vector<std::pair<std::string, std::string>> renderPlots(const GaitViewData& data,
                                                             const std::string& dir);
/// The sweep's J-against-speed chart: plot-sweep.png and plot-sweep.svg in `dir`.
std::vector<std::pair<std::string, std::string>> renderSweepPlots(const SweepResult& sweep,
                                                                  const std::string& dir);
/// The file names renderPlots / renderSweepPlots write, in their order.
std::vector<std::string> plotFileNames();
std::vector<std::string> sweepPlotFileNames();

/// renderPlots / renderSweepPlots, then writes every file as one group, all or nothing (the
/// folder is created if missing). Throws std::runtime_error naming the path at fault.
void writePlots(const GaitViewData& data, const std::string& dir);
void writeSweepPlots(const SweepResult& sweep, const std::string& dir);

}  // namespace gs::ui
