#pragma once
// The result views in the main window's centre: a summary of the solve, the joint curves
// (q, qd and torque of the joints chosen in a checklist), the ground reaction (normal force
// against the weight, friction ratio against μ), the CoP in the sole, and the 3D playback.
// One playback time is shared: the 3D view's, shown as the charts' cursor and the CoP marker.

#include <QStringList>
#include <QTabWidget>

#include <bitset>
#include <optional>
#include <utility>
#include <vector>

#include "ui/core/gait_view_data.hpp"

class QLabel;
class QTextBrowser;
class QListWidget;
class QChartView;
class QScrollArea;

namespace gs {
class PreparedStudy;
struct Study;
}  // namespace gs

namespace gs::ui {

class GaitGlView;
class JointChart;
class GroundForceChart;
class FrictionChart;
class CopView;

class ResultViews : public QTabWidget {
  Q_OBJECT
 public:
  explicit ResultViews(QWidget* parent = nullptr);
  void setResult(const GaitViewData& view);
  /// Back to "no result yet" (another study was opened: the old result is not its result).
  void clearResult();
  /// Marks the shown result as not the study's current one (`note` says why, e.g. "stale:
  /// the study was edited after this run"): in the summary's first line and as the title of
  /// every chart, so an exported chart or report says so too. Empty: current again.
  void setStaleNote(const QString& note);
  const QString& staleNote() const { return stale_note_; }
  /// Pins a run as the reference (`label`, e.g. "run 2 (17:02:11)"): every joint chart and the
  /// ground force chart overlay it dash-dot, and the summary compares the shown result
  /// with it (J, d, speed, CoP margin, impulse; max |Γ| and |q̇| per joint against their
  /// limits). Kept while other results are shown, until clearReference.
  /// `reference_urdf` is its PreparedStudy's urdfPath(): the 3D ghost is drawn only over
  /// the same URDF. An empty view (a run that evaluated nothing) is not a reference: false.
  bool setReference(const GaitViewData& reference, const QString& label,
                    const std::string& reference_urdf = {});
  void clearReference();
  bool hasReference() const { return reference_.has_value(); }
  const QString& referenceLabel() const { return reference_label_; }
  /// The summary's comparison with the reference as HTML (empty without one).
  QString comparisonHtml() const;
  /// Each joint's max |Γ| and max |q̇| over the half step, with its % of the limit; with
  /// `reference`, the reference's beside them (matched by joint name).
  static QString peaksTableHtml(const GaitViewData& shown, const GaitViewData* reference);
  /// The study's joint limit overrides summarised: joints with the same overrides are one
  /// item ("all 12 leg joints: velocity 4 rad/s", "r_knee, l_knee: effort 2 N m").
  static QString overridesInWords(const Study& study);
  /// The report's text (its first page's top): inputs, figures, what limits it, peaks; and,
  /// when `view` is the shown result, its stale note and the comparison with the reference.
  QString reportHtml(const PreparedStudy& prepared, const GaitViewData& view) const;
  /// Whether `view` is the result these views show (by content: callers pass copies).
  bool isShownResult(const GaitViewData& view) const;
  /// The robot the 3D view draws (meshes loaded once per URDF). Throws naming a bad mesh.
  void setModel(const PreparedStudy& prepared);
  /// The 3D view; null where the platform has no OpenGL (the tab then says so).
  GaitGlView* glView() const { return gl_; }
  /// Whether this platform can create an OpenGL context of the renderer's format.
  static bool openGlAvailable();
  const GaitViewData& result() const { return view_; }
  /// The summary as HTML (also the report's text).
  QString summaryHtml() const;
  QTextBrowser* summary() const { return summary_; }

  /// The playback time (s, over any number of half steps): the charts' cursor and the CoP
  /// marker show it within the half step.
  void setTime(double t_s);
  double time_s() const { return time_s_; }
  /// Joints shown in the joint curves (chain order).
  void setJointsShown(std::bitset<12> shown);
  std::bitset<12> jointsShown() const { return shown_; }
  QListWidget* jointList() const { return joint_list_; }
  /// The checklist's right-click choices for joint `row`: "Only r_knee", "r_knee and
  /// l_knee" (its mirror), "The stance leg", "The swing leg", "All joints", each with the
  /// joints it shows. (A double-click on a joint shows it alone.)
  std::vector<std::pair<QString, std::bitset<12>>> jointChoices(int row) const;

  // The live charts (null before the first result).
  JointChart* jointChart(int quantity) const { return joint_charts_[quantity]; }
  GroundForceChart* forceChart() const { return force_; }
  FrictionChart* frictionChart() const { return friction_; }
  /// The views of the joint charts (0 … 2) and of the ground force and friction charts
  /// (3, 4): TimeChartViews (click, hover, zoom, pan, export).
  QChartView* chartView(int i) const {
    return i < 3 ? joint_views_[i] : i == 3 ? force_view_ : friction_view_;
  }
  CopView* copView() const { return cop_; }
  /// The "Per joint" tab: small multiples, one row per joint (q, q̇, Γ), each limit in its
  /// joint's colour and each title naming how close the joint comes to it. Built when the tab
  /// is first shown after a result (rows of the joints unchecked in the checklist hidden).
  QScrollArea* perJointArea() const { return per_joint_; }
  /// Joint i's chart of `quantity` (0 q, 1 q̇, 2 Γ) in that tab; null until it is built.
  JointChart* perJointChart(int joint, int quantity) const {
    return per_joint_charts_[joint][quantity];
  }
  QChartView* perJointView(int joint, int quantity) const {
    return per_joint_views_[joint][quantity];
  }
  /// Builds the per-joint tab's charts now if they are not of the shown result.
  void buildPerJoint();

  /// The file stems exportCharts writes, in order.
  static QStringList chartNames();
  /// Writes every chart as shown (joint selection, cursor) into `dir` as <name>.<format>
  /// (png, svg or pdf), all or nothing; returns the files written. Throws naming the path.
  QStringList exportCharts(const QString& dir, const QString& format) const;
  /// A two-page PDF report: the study's inputs (overrides summarised), the result's figures,
  /// what limits the gait, the peaks against the limits (and, for the shown result with a
  /// pinned reference, the comparison and the overlays), then the joint angles, velocities
  /// and torques, the ground force and the CoP. Throws naming the path.
  void exportReport(const QString& path, const PreparedStudy& prepared,
                    const GaitViewData& view) const;

 Q_SIGNALS:
  void timeChanged(double t_s);

 private:
  void rebuildCharts();
  void applyStaleNote();
  static QString noResultHtml();
  double halfStepTime(double t_s) const;

  void applyReference();
  /// Every chart view that shows a TimeChart: the joint curves, the ground reaction, and the
  /// per-joint tab's (once built).
  std::vector<QChartView*> timeChartViews() const;
  void connectScrub(QChartView* view);

  GaitViewData view_;
  std::optional<GaitViewData> reference_;
  QString reference_label_;
  std::string reference_urdf_;
  bool ghost_stale_ = false;  ///< the 3D view's ghost is not yet of reference_ / the scene
  QString stale_note_;
  double time_s_ = 0.0;
  std::bitset<12> shown_;
  QTextBrowser* summary_ = nullptr;
  QListWidget* joint_list_ = nullptr;
  QChartView* joint_views_[3] = {nullptr, nullptr, nullptr};
  JointChart* joint_charts_[3] = {nullptr, nullptr, nullptr};
  QChartView* force_view_ = nullptr;
  QChartView* friction_view_ = nullptr;
  GroundForceChart* force_ = nullptr;
  FrictionChart* friction_ = nullptr;
  CopView* cop_ = nullptr;
  QScrollArea* per_joint_ = nullptr;
  QWidget* per_joint_rows_[12] = {};
  QChartView* per_joint_views_[12][3] = {};
  JointChart* per_joint_charts_[12][3] = {};
  bool per_joint_built_ = false;  ///< its charts are of view_ (and of reference_)
  GaitGlView* gl_ = nullptr;
  QLabel* gl_message_ = nullptr;
  std::string scene_urdf_;  // the URDF the 3D view's scene was loaded from
};

}  // namespace gs::ui
