#include "cli_plots.hpp"
#include "ui/charts/sim_charts.hpp"

#include <QApplication>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <stdexcept>

#include "cli.hpp"
#include "ui/charts/chart_export.hpp"
#include "ui/charts/map_chart.hpp"
#include "ui/core/gait_view_data.hpp"

namespace gs::cli {
namespace {

void qtMessage(QtMsgType type, const QMessageLogContext&, const QString& message) {
  if (type == QtCriticalMsg || type == QtFatalMsg) {
    std::fprintf(stderr, "gaitstudio-cli: Qt: %s\n", message.toLocal8Bit().constData());
  }
}

}  // namespace

struct PlotSession::Qt {
  // QApplication keeps references to argc and argv: they live as long as it does.
  int argc = 1;
  char name[16] = "gaitstudio-cli";
  char* argv[2] = {name, nullptr};
  std::unique_ptr<QApplication> app;
};

PlotSession::PlotSession() : qt_(std::make_unique<Qt>()) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  qInstallMessageHandler(qtMessage);
  qt_->app = std::make_unique<QApplication>(qt_->argc, qt_->argv);
}

PlotSession::~PlotSession() {
  qt_->app.reset();
  qInstallMessageHandler(nullptr);
}

std::vector<std::pair<std::string, std::string>> PlotSession::resultPlots(
    const PreparedStudy& prepared, const SolveResult& result, const std::string& dir) const {
  return ui::renderPlots(ui::GaitViewData::from(prepared, result), dir);
}

std::vector<std::pair<std::string, std::string>> PlotSession::sweepPlots(
    const SweepResult& sweep, const std::string& dir) const {
  return ui::renderSweepPlots(sweep, dir);
}

std::vector<std::pair<std::string, std::string>> PlotSession::simulationPlots(
    const PreparedStudy& prepared, const SimulationResult& sim, const std::string& dir) const {
  return ui::renderSimulationPlots(prepared, sim, dir);
}

void PlotSession::checkMapMetrics(const std::vector<std::string>& metrics,
                                  const std::vector<std::string>& joints, bool max_speed) const {
  for (const std::string& m : metrics) {
    try {
      ui::checkMapMetric(m, joints, max_speed);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--metric: ") + e.what());
    }
  }
}

std::vector<std::pair<std::string, std::string>> PlotSession::mapPlots(
    const std::string& map_json, const std::vector<std::string>& metrics,
    const std::string& dir) const {
  const nlohmann::json map = nlohmann::json::parse(map_json);
  return ui::renderMapPlots(map, metrics, dir);
}

}  // namespace gs::cli
