#pragma once
// The GaitStudio main window: the study editor (dock), live solver progress (dock), the
// result views (tabs), File / Edit / Run / View / Export menus, recent files, drag-and-drop
// of .urdf and study files, and QSettings persistence (window layout, recent files, last
// study). Bad input never replaces the current study: each failure shows a dialog naming
// what is wrong and where.

#include <QMainWindow>
#include <QPointer>
#include <QStringList>

#include <memory>

#include "run/trajectory_export.hpp"
#include "ui/widgets/engine_runner.hpp"

class QAction;
class QLabel;
class QMenu;
class QShortcut;
class QTabWidget;

namespace gs::ui {

class StudyDocument;
class StudyEditor;
class ProgressPanel;
class ResultViews;
class RunHistory;
class SweepDialog;
class DesignStudyDialog;
class SimulationDialog;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  struct Options {
    /// Study to open; empty: the last one (QSettings), else the bundled paper study.
    QString study_path;
    bool restore_settings = true;
  };
  explicit MainWindow(const Options& options, QWidget* parent = nullptr);
  ~MainWindow() override;

  /// The bundled paper study (resources/studies/spejbl-paper.json).
  static QString bundledStudyPath();

  // Commands (also the menus' actions). Each reports failure in a dialog and keeps the
  // current study; the bool says whether it succeeded.
  /// Opens a study file; a result file (format gaitstudio.result: the CLI's result.json, a
  /// sweep's result-v*.json, an export) is shown with openResult instead.
  bool openStudy(const QString& path);
  /// Shows a result file's gait in every view, labelled with where it came from; the study
  /// in the editor stays (the banner says whether the result is that study's).
  bool openResult(const QString& path);
  /// Shows a sweep file (`gaitstudio-cli sweep`'s sweep.json and its result files) in the
  /// sweep dialog, whose points open as for a sweep run here.
  bool openSweep(const QString& path);
  /// A map.json of `gaitstudio-cli map` or `merge`, shown in the design study dialog.
  bool openMap(const QString& path);
  /// The velocity sweep dialog (made on first use).
  SweepDialog* sweepDialog();
  /// Run ▸ Design study… (made on first use).
  DesignStudyDialog* designStudyDialog();
  /// Run ▸ Simulate in MuJoCo… (made on first use): simulates the shown result.
  SimulationDialog* simulationDialog();
  /// Points the current study at another URDF (an undoable edit; File ▸ Open URDF…).
  bool openUrdf(const QString& path);
  /// A new study for a robot (File ▸ New Study from URDF…, or a URDF dropped on the window):
  /// the analysis `gaitstudio-cli init` does, shown in a dialog (what was found, the scaled
  /// settings, the limits left to set); on Save, the study is written where the user
  /// chooses and opened. Cancel anywhere, or a URDF the analysis refuses, keeps the current
  /// study and writes nothing.
  bool newStudyFromUrdf(const QString& urdf_path);
  bool saveStudy();
  bool saveStudyAs(const QString& path);
  /// Starts a solve; with an invalid entry, says why in the status bar and goes to it.
  bool startOptimise();
  /// The status bar's "Run is off: …" (null-free; hidden while Run is possible).
  QLabel* runBlockedLabel() const { return run_blocked_; }
  /// "Cannot optimise: <the first refused entry, in words>", and focus on that entry.
  void showWhyRunIsOff();
  void cancelRun();
  bool exportTrajectoriesCsv(const QString& path);
  bool exportTrajectoriesJson(const QString& path);
  /// trajectory.csv of the shown result (the robot-ready export: N steps, resampled, world
  /// frame; engine/run/trajectory_export.hpp), written atomically; refused options or a
  /// failed write get a dialog and write nothing.
  bool exportRobotTrajectory(const QString& path, const TrajectoryExportOptions& options);
  /// Every chart of the current result into `dir` as <name>.<format> (png, svg or pdf).
  bool exportCharts(const QString& dir, const QString& format);
  /// A one-page PDF: the study's inputs, the result's figures and the four main plots.
  bool exportReport(const QString& path);
  /// Shows the result of a solve (from a run, or a sweep point) in every view.
  void showOutcome(const SolveOutcome& outcome);

  StudyDocument* document() const { return doc_; }
  StudyEditor* editor() const { return editor_; }
  ProgressPanel* progressPanel() const { return progress_; }
  ResultViews* resultViews() const { return views_; }
  /// The Runs dock: every run of the session, one of them the pinned reference.
  RunHistory* runHistory() const { return history_; }
  EngineRunner* runner() const { return runner_; }
  const SolveOutcome* lastOutcome() const { return last_.result ? &last_ : nullptr; }
  /// Whether the shown result answers another study than the one in the editor (edited
  /// since, another model, a sweep point's or a file's own study): the banner above the
  /// views and every chart then say so.
  bool resultIsStale() const;
  /// The line above the result views: where the shown result came from, and whether it is
  /// stale (hidden when there is no result).
  QLabel* resultBanner() const { return result_banner_; }
  QAction* action(const QString& name) const;
  QStringList recentFiles() const { return recent_; }
  /// The text of the last error dialog shown (for tests and the status bar).
  const QString& lastError() const { return last_error_; }

 Q_SIGNALS:
  /// A run ended (converged, infeasible, cancelled or failed) and the views show it.
  void runFinished(const gs::ui::SolveOutcome& outcome);

 protected:
  void closeEvent(QCloseEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

 private:
  void buildActions();
  void buildMenus();
  void updateActions();
  void updateTitle();
  void addRecent(const QString& path);
  /// Where a file dialog starts: the folder last chosen for `key` ("openFolder",
  /// "urdfFolder", "exportFolder"; QSettings), else the study's folder.
  QString dialogFolder(const QString& key) const;
  void rememberFolder(const QString& key, const QString& chosen_file);
  void rebuildRecentMenu();
  void showError(const QString& title, const QString& text);
  /// Runs `f`; if it throws, shows the error under `title` and returns false.
  template <class F>
  bool attempt(const QString& title, F&& f);
  void onSolveFinished(const SolveOutcome& outcome);
  QString describe(const SolveOutcome& outcome) const;
  bool openDroppedOrChosen(const QString& path);
  /// Opens a study file into the document (no questions asked: the callers asked them).
  bool loadStudy(const QString& path);
  /// With unsaved edits: asks Save / Discard / Cancel; true if the study may be replaced.
  bool maybeSave();
  /// With a run or sweep in flight: asks whether to stop it before opening `what` (the
  /// dialog adds `consequence`); on yes, cancels it and joins the worker (its outcome is
  /// handed over first, to the study it belongs to). True if nothing runs any more.
  bool stopRunBeforeOpening(const QString& what, const QString& consequence);
  /// Drops the shown result, the progress curve and the sweep dialog's points: they belong
  /// to the study that was just replaced.
  void clearResult();
  /// "Opened PATH" in the status bar, with the leg limits a run still waits for.
  void showOpened();
  /// The banner and the views' stale note, from the shown result and the document's study.
  void updateResultBanner();

  StudyDocument* doc_ = nullptr;
  StudyEditor* editor_ = nullptr;
  ProgressPanel* progress_ = nullptr;
  RunHistory* history_ = nullptr;
  ResultViews* views_ = nullptr;
  EngineRunner* runner_ = nullptr;
  QPointer<SweepDialog> sweep_;
  QPointer<DesignStudyDialog> design_;
  QPointer<SimulationDialog> sim_;
  QMenu* recent_menu_ = nullptr;
  QLabel* run_label_ = nullptr;
  QLabel* run_blocked_ = nullptr;
  QShortcut* run_off_ = nullptr;  ///< Ctrl+R while Run is off: says why
  QLabel* result_banner_ = nullptr;
  QStringList recent_;
  SolveOutcome last_;
  QString last_error_;
  bool restore_settings_ = true;
  bool closing_ = false;
};

}  // namespace gs::ui
