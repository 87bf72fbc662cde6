#include "ui/charts/chart_export.hpp"

#include "ui/charts/time_chart.hpp"

#include <QBuffer>
#include <QCoreApplication>
#include <QGraphicsLayout>
#include <QGraphicsScene>
#include <QImage>
#include <QPdfWriter>
#include <QSvgGenerator>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "ui/charts/cop_view.hpp"
#include "ui/charts/ground_charts.hpp"
#include "ui/charts/joint_chart.hpp"
#include "ui/charts/sweep_chart.hpp"

namespace gs::ui {
namespace {

namespace fs = std::filesystem;

std::string toStd(const QByteArray& bytes) {
  return std::string(bytes.constData(), static_cast<std::size_t>(bytes.size()));
}

void checkSize(const ExportOptions& o) {
  if (o.size_px.width() < 1 || o.size_px.height() < 1 || o.size_px.width() > 20000 ||
      o.size_px.height() > 20000) {
    throw std::invalid_argument("export size " + std::to_string(o.size_px.width()) + "x" +
                                std::to_string(o.size_px.height()) +
                                ": expected 1 … 20000 logical pixels each way");
  }
  if (!(o.png_scale > 0 && o.png_scale <= 8)) {
    throw std::invalid_argument("export png_scale " + std::to_string(o.png_scale) +
                                ": expected (0, 8]");
  }
}

void writeBytes(const std::string& path, const QByteArray& bytes) {
  writeFileAtomically(path, toStd(bytes));
}

const ExportOptions kChartOptions{QSize(960, 600), 2.0, QString()};
const ExportOptions kCopOptions{QSize(520, 720), 2.0, QString()};

}  // namespace

ExportFormat exportFormatFromPath(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".png") return ExportFormat::Png;
  if (ext == ".svg") return ExportFormat::Svg;
  if (ext == ".pdf") return ExportFormat::Pdf;
  throw std::invalid_argument(path + ": unknown export format '" + ext +
                              "' (expected .png, .svg or .pdf)");
}

const char* fileSuffix(ExportFormat f) {
  switch (f) {
    case ExportFormat::Png: return ".png";
    case ExportFormat::Svg: return ".svg";
    default: return ".pdf";
  }
}

QByteArray renderToBytes(const PaintFunction& paint, ExportFormat format, const ExportOptions& o) {
  checkSize(o);
  const QRectF target(QPointF(0, 0), QSizeF(o.size_px));
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  switch (format) {
    case ExportFormat::Png: {
      const QSize px(static_cast<int>(std::lround(o.size_px.width() * o.png_scale)),
                     static_cast<int>(std::lround(o.size_px.height() * o.png_scale)));
      QImage image(px, QImage::Format_ARGB32_Premultiplied);
      if (image.isNull()) throw std::runtime_error("cannot allocate a PNG image of that size");
      image.fill(Qt::white);
      {
        QPainter p(&image);
        p.setRenderHints(QPainter::Antialiasing | QPainter::TextAntialiasing |
                         QPainter::SmoothPixmapTransform);
        p.scale(o.png_scale, o.png_scale);
        paint(p, target);
      }
      if (!image.save(&buffer, "PNG")) throw std::runtime_error("cannot encode the PNG image");
      break;
    }
    case ExportFormat::Svg: {
      QSvgGenerator svg;
      svg.setOutputDevice(&buffer);
      svg.setSize(o.size_px);
      svg.setViewBox(QRect(QPoint(0, 0), o.size_px));
      svg.setResolution(96);
      svg.setTitle(o.title);
      svg.setDescription(QStringLiteral("GaitStudio"));
      QPainter p;
      if (!p.begin(&svg)) throw std::runtime_error("cannot start the SVG painter");
      p.setRenderHints(QPainter::Antialiasing | QPainter::TextAntialiasing);
      paint(p, target);
      p.end();
      break;
    }
    case ExportFormat::Pdf: {
      QPdfWriter pdf(&buffer);
      pdf.setCreator(QStringLiteral("GaitStudio"));
      pdf.setTitle(o.title);
      pdf.setResolution(96);  // one device unit per logical pixel
      pdf.setPageSize(QPageSize(QSizeF(o.size_px) * (72.0 / 96.0), QPageSize::Point, QString(),
                                QPageSize::ExactMatch));
      pdf.setPageMargins(QMarginsF(0, 0, 0, 0));
      QPainter p;
      if (!p.begin(&pdf)) throw std::runtime_error("cannot start the PDF painter");
      p.setRenderHints(QPainter::Antialiasing | QPainter::TextAntialiasing);
      // The page's device rectangle may differ from the logical size by rounding: fit it.
      const QRect page = p.viewport();
      p.scale(page.width() / target.width(), page.height() / target.height());
      paint(p, target);
      p.end();
      break;
    }
  }
  buffer.close();
  if (bytes.isEmpty())
    throw std::runtime_error(std::string("rendering produced no ") + fileSuffix(format) + " data");
  return bytes;
}

QByteArray renderChart(QChart& chart, ExportFormat format, const ExportOptions& o) {
  checkSize(o);
  std::unique_ptr<QGraphicsScene> scratch;
  QGraphicsScene* scene = chart.scene();
  const QRectF old_geometry = chart.geometry();
  if (scene == nullptr) {
    scratch = std::make_unique<QGraphicsScene>();
    scene = scratch.get();
    scene->addItem(&chart);
  }
  chart.setGeometry(QRectF(chart.pos(), QSizeF(o.size_px)));
  // Qt Charts lays out its axes and series on posted layout requests: run them now.
  auto layOut = [&] {
    if (chart.layout() != nullptr) chart.layout()->activate();
    QCoreApplication::sendPostedEvents(&chart, QEvent::LayoutRequest);
    QCoreApplication::sendPostedEvents();
  };
  layOut();
  // A time chart spaces its value ticks for its plot's height from the event loop; here, for
  // the exported size, now, and is laid out again with them.
  if (auto* time_chart = qobject_cast<TimeChart*>(&chart)) {
    time_chart->fitValueTicks();
    layOut();
  }
  const QRectF source = chart.sceneBoundingRect();
  QByteArray bytes;
  try {
    bytes = renderToBytes(
        [&](QPainter& p, const QRectF& target) { scene->render(&p, target, source); }, format, o);
  } catch (...) {
    if (scratch)
      scratch->removeItem(&chart);
    else
      chart.setGeometry(old_geometry);
    throw;
  }
  if (scratch)
    scratch->removeItem(&chart);  // the caller keeps the chart
  else
    chart.setGeometry(old_geometry);
  return bytes;
}

QByteArray renderCopView(const GaitViewData& data, double cursor_t_s, ExportFormat format,
                         const ExportOptions& o) {
  return renderToBytes(
      [&](QPainter& p, const QRectF& target) { paintCopView(p, target, data, cursor_t_s); }, format,
      o);
}

void exportChart(QChart& chart, const std::string& path, const ExportOptions& o) {
  const ExportFormat f = exportFormatFromPath(path);
  QByteArray bytes;
  try {
    bytes = renderChart(chart, f, o);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  writeBytes(path, bytes);
}

void exportCopView(const GaitViewData& data, double cursor_t_s, const std::string& path,
                   const ExportOptions& o) {
  const ExportFormat f = exportFormatFromPath(path);
  QByteArray bytes;
  try {
    bytes = renderCopView(data, cursor_t_s, f, o);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  writeBytes(path, bytes);
}

std::vector<std::string> plotFileNames() {
  std::vector<std::string> names;
  for (const char* stem : {"plot-joint-angles", "plot-joint-velocities", "plot-joint-torques",
                           "plot-ground-force", "plot-friction-ratio", "plot-cop"}) {
    for (const char* ext : {".png", ".svg"}) names.push_back(std::string(stem) + ext);
  }
  return names;
}

std::vector<std::string> sweepPlotFileNames() {
  return {"plot-sweep.png", "plot-sweep.svg"};
}

std::vector<std::pair<std::string, std::string>> renderPlots(const GaitViewData& d,
                                                             const std::string& dir) {
  if (d.empty()) throw std::invalid_argument("plots: the result has no samples");
  std::vector<std::pair<std::string, std::string>> files;
  auto both = [&](const std::string& stem, const std::function<QByteArray(ExportFormat)>& render) {
    for (ExportFormat f : {ExportFormat::Png, ExportFormat::Svg}) {
      files.push_back({(fs::path(dir) / (stem + fileSuffix(f))).string(), toStd(render(f))});
    }
  };
  auto chart = [&](const std::string& stem, QChart& c) {
    ExportOptions o = kChartOptions;
    o.title = c.title();
    both(stem, [&](ExportFormat f) { return renderChart(c, f, o); });
  };
  JointChart q(d, JointQuantity::Position), qd(d, JointQuantity::Velocity),
      torque(d, JointQuantity::Torque);
  GroundForceChart force(d);
  FrictionChart friction(d);
  chart("plot-joint-angles", q);
  chart("plot-joint-velocities", qd);
  chart("plot-joint-torques", torque);
  chart("plot-ground-force", force);
  chart("plot-friction-ratio", friction);
  ExportOptions cop = kCopOptions;
  cop.title = QStringLiteral("Centre of pressure");
  both("plot-cop", [&](ExportFormat f) {
    return renderCopView(d, std::numeric_limits<double>::quiet_NaN(), f, cop);
  });
  return files;
}

std::vector<std::pair<std::string, std::string>> renderSweepPlots(const SweepResult& sw,
                                                                  const std::string& dir) {
  SweepChart chart(sw);
  ExportOptions o = kChartOptions;
  o.title = chart.title();
  std::vector<std::pair<std::string, std::string>> files;
  for (ExportFormat f : {ExportFormat::Png, ExportFormat::Svg}) {
    files.push_back({(fs::path(dir) / (std::string("plot-sweep") + fileSuffix(f))).string(),
                     toStd(renderChart(chart, f, o))});
  }
  return files;
}

namespace {
void writeGroup(const std::vector<std::pair<std::string, std::string>>& files,
                const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir, ec)) {
    throw std::runtime_error(dir + ": cannot create the output folder" +
                             (ec ? " (" + ec.message() + ")" : ""));
  }
  writeFilesAtomically(files);
}
}  // namespace

void writePlots(const GaitViewData& d, const std::string& dir) {
  writeGroup(renderPlots(d, dir), dir);
}
void writeSweepPlots(const SweepResult& sw, const std::string& dir) {
  writeGroup(renderSweepPlots(sw, dir), dir);
}

}  // namespace gs::ui
