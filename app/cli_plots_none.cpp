// --plots in a build without the Qt layer: refused before anything runs.
#include "cli.hpp"
#include "cli_plots.hpp"

namespace gs::cli {

struct PlotSession::Qt {};

PlotSession::PlotSession() {
  throw UsageError(
      "--plots: this gaitstudio-cli was built without the Qt layer (GAITSTUDIO_BUILD_APP=OFF)");
}
PlotSession::~PlotSession() = default;

std::vector<std::pair<std::string, std::string>> PlotSession::resultPlots(
    const PreparedStudy&, const SolveResult&, const std::string&) const {
  return {};
}
std::vector<std::pair<std::string, std::string>> PlotSession::sweepPlots(const SweepResult&,
                                                                         const std::string&) const {
  return {};
}

std::vector<std::pair<std::string, std::string>> PlotSession::simulationPlots(
    const PreparedStudy&, const SimulationResult&, const std::string&) const {
  return {};
}

void PlotSession::checkMapMetrics(const std::vector<std::string>&, const std::vector<std::string>&,
                                  bool) const {}
std::vector<std::pair<std::string, std::string>> PlotSession::mapPlots(
    const std::string&, const std::vector<std::string>&, const std::string&) const {
  return {};
}

}  // namespace gs::cli
