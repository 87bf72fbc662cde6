#pragma once
// --plots: the charts of ui/charts/ rendered headless for optimize, sweep and map. Built only with
// the Qt layer (GAITSTUDIO_BUILD_APP); without it, --plots is refused as a usage error.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "optim/solver.hpp"
#include "run/prepared_study.hpp"
#include "run/sweep.hpp"

namespace gs {
struct SimulationResult;
}

namespace gs::cli {

/// Qt for the lifetime of one command: a QApplication (Qt Charts draws through
/// QGraphicsScene, which needs one) on the offscreen platform unless QT_QPA_PLATFORM names
/// another, so plots need no display. Qt's own debug and warning messages are dropped (the
/// command's output stays its own); critical ones go to stderr. Create it after the command
/// line and the study were accepted, before the solve.
class PlotSession {
 public:
  PlotSession();
  ~PlotSession();
  PlotSession(const PlotSession&) = delete;
  PlotSession& operator=(const PlotSession&) = delete;

  /// optimize's plots of `result` (ui::renderPlots), as (path in `dir`, bytes); writes nothing.
  std::vector<std::pair<std::string, std::string>> resultPlots(const PreparedStudy& prepared,
                                                               const SolveResult& result,
                                                               const std::string& dir) const;
  /// sweep's J-against-speed chart (ui::renderSweepPlots); writes nothing.
  std::vector<std::pair<std::string, std::string>> sweepPlots(const SweepResult& sweep,
                                                              const std::string& dir) const;
  /// simulate's charts (ui::renderSimulationPlots): sim-tracking-error, sim-cop-x, sim-cop-y,
  /// sim-normal-force, .png and .svg, in `dir`; writes nothing.
  std::vector<std::pair<std::string, std::string>> simulationPlots(const PreparedStudy& prepared,
                                                                   const SimulationResult& sim,
                                                                   const std::string& dir) const;
  /// map's --metric names checked for a map of the chain's `joints` (with or without
  /// --max-speed): throws UsageError naming the bad one and the valid ones.
  void checkMapMetrics(const std::vector<std::string>& metrics,
                       const std::vector<std::string>& joints, bool max_speed) const;
  /// map's charts of `metrics` from its map.json text (ui::renderMapPlots): map-<metric>.png
  /// and .svg in `dir`; writes nothing.
  std::vector<std::pair<std::string, std::string>> mapPlots(const std::string& map_json,
                                                            const std::vector<std::string>& metrics,
                                                            const std::string& dir) const;

 private:
  struct Qt;
  std::unique_ptr<Qt> qt_;
};

}  // namespace gs::cli
