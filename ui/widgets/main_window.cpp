#include "ui/widgets/main_window.hpp"

#include <QAbstractButton>
#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QFontDatabase>
#include <QGuiApplication>
#include <QJsonDocument>
#include <QJsonObject>
#include <QKeySequence>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QScreen>
#include <QSettings>
#include <QShortcut>
#include <QStatusBar>
#include <QTimer>
#include <QUndoStack>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/study.hpp"
#include "run/result.hpp"
#include "run/study_defaults.hpp"
#include "run/trajectory_export.hpp"
#include "ui/widgets/design_study_dialog.hpp"
#include "ui/widgets/progress_panel.hpp"
#include "ui/widgets/result_views.hpp"
#include "ui/widgets/run_history.hpp"
#include "ui/widgets/simulation_dialog.hpp"
#include "ui/widgets/study_document.hpp"
#include "ui/widgets/study_editor.hpp"
#include "ui/widgets/sweep_dialog.hpp"
#include "ui/widgets/trajectory_export_dialog.hpp"

#ifndef GAITSTUDIO_RESOURCES_DIR
#error "GAITSTUDIO_RESOURCES_DIR must name the resources folder"
#endif

namespace gs::ui {
namespace {

constexpr int kMaxRecent = 8;

bool isStudyFile(const QString& path) {
  return path.endsWith(".json", Qt::CaseInsensitive);
}
bool isUrdfFile(const QString& path) {
  return path.endsWith(".urdf", Qt::CaseInsensitive);
}

/// The top-level "format" of a JSON file ("gaitstudio.study", "gaitstudio.result", …);
/// empty if it cannot be read or has none (then it is opened as a study, whose loader says
/// what is wrong).
QString jsonFormat(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly) || f.size() > (qint64{256} << 20)) return {};
  return QJsonDocument::fromJson(f.readAll()).object().value("format").toString();
}

}  // namespace

QString MainWindow::bundledStudyPath() {
  return QStringLiteral(GAITSTUDIO_RESOURCES_DIR "/studies/spejbl-paper.json");
}

MainWindow::MainWindow(const Options& options, QWidget* parent)
    : QMainWindow(parent), restore_settings_(options.restore_settings) {
  setObjectName("MainWindow");
  setAcceptDrops(true);
  doc_ = new StudyDocument(this);
  runner_ = new EngineRunner(this);

  QSettings settings;
  if (restore_settings_) recent_ = settings.value("recentFiles").toStringList();

  // A study must be loaded before the editor exists: the requested one, the last one, the
  // bundled one.
  // `gaitstudio RESULT.json` or `SWEEP.json`: the last (or bundled) study opens, then the
  // file is shown once the window is up.
  QString show_after;
  if (!options.study_path.isEmpty()) {
    const QString format = jsonFormat(options.study_path);
    if (format == QLatin1String("gaitstudio.result") ||
        format == QLatin1String("gaitstudio.sweep") || format == QLatin1String("gaitstudio.map"))
      show_after = options.study_path;
  }
  const QString study_path = show_after.isEmpty() ? options.study_path : QString();
  QStringList candidates;
  if (!study_path.isEmpty()) candidates << study_path;
  if (restore_settings_ && study_path.isEmpty()) {
    const QString last = settings.value("lastStudy").toString();
    if (!last.isEmpty()) candidates << last;
  }
  candidates << bundledStudyPath();
  QString load_error;
  for (const QString& c : candidates) {
    try {
      doc_->load(c);
      break;
    } catch (const std::exception& e) {
      if (load_error.isEmpty()) load_error = QString::fromStdString(e.what());
    }
  }
  if (doc_->path().isEmpty())
    throw std::runtime_error("cannot open the bundled study: " + load_error.toStdString());

  editor_ = new StudyEditor(doc_, this);
  auto* editor_dock = new QDockWidget(tr("Study"), this);
  editor_dock->setObjectName("StudyDock");
  editor_dock->setWidget(editor_);
  addDockWidget(Qt::LeftDockWidgetArea, editor_dock);

  progress_ = new ProgressPanel(this);
  auto* progress_dock = new QDockWidget(tr("Solver progress"), this);
  progress_dock->setObjectName("ProgressDock");
  progress_dock->setWidget(progress_);
  addDockWidget(Qt::BottomDockWidgetArea, progress_dock);

  // Every run of the session, with what changed before it; one can be pinned as the
  // reference the charts and the summary compare against. Tabbed with the progress.
  history_ = new RunHistory([this](const QString& key) { return editor_->nameOf(key); }, this);
  auto* history_dock = new QDockWidget(tr("Runs"), this);
  history_dock->setObjectName("RunsDock");
  history_dock->setWidget(history_);
  addDockWidget(Qt::BottomDockWidgetArea, history_dock);
  tabifyDockWidget(progress_dock, history_dock);
  progress_dock->raise();

  // The result views under a one-line banner: where the shown result came from, and whether
  // it is still the study's.
  auto* centre = new QWidget(this);
  auto* centre_layout = new QVBoxLayout(centre);
  centre_layout->setContentsMargins(0, 0, 0, 0);
  centre_layout->setSpacing(0);
  result_banner_ = new QLabel(centre);
  result_banner_->setObjectName("resultBanner");
  result_banner_->setWordWrap(true);
  result_banner_->setContentsMargins(8, 4, 8, 4);
  result_banner_->hide();
  views_ = new ResultViews(centre);
  centre_layout->addWidget(result_banner_);
  centre_layout->addWidget(views_, 1);
  setCentralWidget(centre);

  run_label_ = new QLabel(this);
  statusBar()->addPermanentWidget(run_label_);
  // Why Run is off, while it is: the first refused entry in words; a click goes there.
  run_blocked_ = new QLabel(this);
  run_blocked_->setObjectName("runBlocked");
  run_blocked_->setTextFormat(Qt::RichText);
  run_blocked_->hide();
  statusBar()->addPermanentWidget(run_blocked_);
  connect(run_blocked_, &QLabel::linkActivated, this, [this] { showWhyRunIsOff(); });

  buildActions();
  buildMenus();
  connect(doc_, &StudyDocument::studyChanged, this, [this] {
    updateActions();
    updateTitle();
    updateResultBanner();
  });
  connect(doc_, &StudyDocument::modifiedChanged, this, [this] { updateTitle(); });
  connect(doc_, &StudyDocument::pathChanged, this, [this](const QString& p) {
    addRecent(p);
    updateTitle();
  });
  connect(editor_, &StudyEditor::validityChanged, this, [this] { updateActions(); });
  connect(editor_, &StudyEditor::errorsChanged, this, [this] { updateActions(); });
  connect(runner_, &EngineRunner::solveProgress, progress_, &ProgressPanel::addIteration);
  connect(runner_, &EngineRunner::solveFinished, this, &MainWindow::onSolveFinished);
  connect(history_, &RunHistory::showRequested, this, [this](int i) {
    if (i >= 0 && i < static_cast<int>(history_->records().size()))
      showOutcome(history_->records()[static_cast<std::size_t>(i)].outcome);
  });
  connect(history_, &RunHistory::referenceChanged, this, [this](int i) {
    if (i < 0 || i >= static_cast<int>(history_->records().size())) {
      views_->clearReference();
      statusBar()->showMessage(tr("No reference run"));
      return;
    }
    const RunRecord& r = history_->records()[static_cast<std::size_t>(i)];
    const QString label =
        tr("run %1 (%2)").arg(r.number).arg(r.finished.toString(QStringLiteral("HH:mm:ss")));
    if (!views_->setReference(
            r.outcome.view, label,
            r.outcome.prepared ? r.outcome.prepared->urdfPath() : std::string())) {
      statusBar()->showMessage(tr("Run %1 has no gait to compare with").arg(r.number));
      return;
    }
    statusBar()->showMessage(tr("Reference: %1, dash-dot in the charts").arg(label));
  });
  connect(runner_, &EngineRunner::idle, this, [this] { updateActions(); });
  connect(runner_, &EngineRunner::started, this, [this] { updateActions(); });
  connect(doc_, &StudyDocument::modelProblem, this, [this](const QString& m) {
    QTimer::singleShot(0, this, [this, m] { showError(tr("The model cannot be loaded"), m); });
  });

  // 1500x950, or less on a smaller screen (1366x768 keeps its status bar and right edge);
  // the docks take their share of what there is. The offscreen platform's 800x600 "screen"
  // is not one a user sees: there the window keeps its full size.
  QSize size(1500, 950);
  const QScreen* screen = QGuiApplication::primaryScreen();
  const bool real_screen = screen &&
                           QGuiApplication::platformName() != QLatin1String("offscreen") &&
                           QGuiApplication::platformName() != QLatin1String("minimal");
  if (real_screen) {
    const QRect avail = screen->availableGeometry();
    size = size.boundedTo(QSize(avail.width() - 16, avail.height() - 40));  // frame, title bar
  }
  resize(size);
  resizeDocks({editor_dock}, {std::min(440, size.width() * 3 / 10)}, Qt::Horizontal);
  resizeDocks({progress_dock}, {std::min(290, size.height() * 3 / 10)}, Qt::Vertical);
  if (restore_settings_) {
    restoreGeometry(settings.value("geometry").toByteArray());
    restoreState(settings.value("windowState").toByteArray());
    // A layout saved on a larger screen is brought back inside this one.
    if (real_screen) {
      const QRect avail = screen->availableGeometry();
      if (width() > avail.width() || height() > avail.height()) {
        resize(size);
        move(avail.topLeft());
      }
    }
  }
  addRecent(doc_->path());
  updateActions();
  updateTitle();
  showOpened();
  if (!load_error.isEmpty() && !study_path.isEmpty() &&
      doc_->path() != QFileInfo(study_path).absoluteFilePath()) {
    last_error_ = load_error;
    statusBar()->showMessage(tr("Could not open %1: %2").arg(study_path, load_error));
  }
  if (!show_after.isEmpty())
    QTimer::singleShot(0, this, [this, show_after] { openStudy(show_after); });
}

MainWindow::~MainWindow() {
  // The runner's destructor cancels and joins; do it first, while the views still exist.
  runner_->cancel();
  runner_->wait();
  // Children outlive this destructor's body (QObject deletes them later): their signals must
  // no longer reach this half-destroyed window (clearing the undo stack emits cleanChanged).
  QObject::disconnect(doc_, nullptr, this, nullptr);
  QObject::disconnect(runner_, nullptr, this, nullptr);
  QObject::disconnect(editor_, nullptr, this, nullptr);
}

QAction* MainWindow::action(const QString& name) const {
  return findChild<QAction*>(name);
}

void MainWindow::buildActions() {
  auto make = [this](const QString& name, const QString& text, const QKeySequence& key = {}) {
    auto* a = new QAction(text, this);
    a->setObjectName(name);
    if (!key.isEmpty()) a->setShortcut(key);
    return a;
  };
  connect(make("actionOpenStudy", tr("&Open Study or Result…"), QKeySequence::Open),
          &QAction::triggered, this, [this] {
            const QString p = QFileDialog::getOpenFileName(
                this, tr("Open a study or a result"), dialogFolder("openFolder"),
                tr("Studies and results (*.json);;All files (*)"));
            rememberFolder("openFolder", p);
            if (!p.isEmpty()) openStudy(p);
          });
  connect(make("actionNewStudyFromUrdf", tr("&New Study from URDF…"), QKeySequence::New),
          &QAction::triggered, this, [this] {
            const QString p = QFileDialog::getOpenFileName(this, tr("New study from URDF"),
                                                           dialogFolder("urdfFolder"),
                                                           tr("URDF (*.urdf);;All files (*)"));
            rememberFolder("urdfFolder", p);
            if (!p.isEmpty()) newStudyFromUrdf(p);
          });
  connect(make("actionOpenUrdf", tr("Open &URDF…")), &QAction::triggered, this, [this] {
    const QString p = QFileDialog::getOpenFileName(
        this, tr("Open URDF"), dialogFolder("urdfFolder"), tr("URDF (*.urdf);;All files (*)"));
    rememberFolder("urdfFolder", p);
    if (!p.isEmpty()) openUrdf(p);
  });
  connect(make("actionSave", tr("&Save Study"), QKeySequence::Save), &QAction::triggered, this,
          [this] { saveStudy(); });
  connect(make("actionSaveAs", tr("Save Study &As…"), QKeySequence::SaveAs), &QAction::triggered,
          this, [this] {
            const QString p = QFileDialog::getSaveFileName(this, tr("Save study as"), doc_->path(),
                                                           tr("Studies (*.json)"));
            if (!p.isEmpty()) saveStudyAs(p);
          });
  connect(make("actionQuit", tr("&Quit"), QKeySequence::Quit), &QAction::triggered, this,
          &QWidget::close);
  QAction* undo = doc_->undoStack()->createUndoAction(this, tr("&Undo"));
  undo->setObjectName("actionUndo");
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = doc_->undoStack()->createRedoAction(this, tr("&Redo"));
  redo->setObjectName("actionRedo");
  redo->setShortcut(QKeySequence::Redo);
  connect(make("actionRun", tr("&Optimise"), QKeySequence(Qt::CTRL | Qt::Key_R)),
          &QAction::triggered, this, [this] { startOptimise(); });
  // Ctrl+R while Run is off (a disabled action's shortcut does nothing): say why, go there.
  run_off_ = new QShortcut(QKeySequence(Qt::CTRL | Qt::Key_R), this);
  run_off_->setObjectName("runOffShortcut");
  run_off_->setEnabled(false);  // updateActions keeps it the opposite of Run
  connect(run_off_, &QShortcut::activated, this, [this] { showWhyRunIsOff(); });
  connect(make("actionCancel", tr("&Cancel"), QKeySequence(Qt::Key_Escape)), &QAction::triggered,
          this, &MainWindow::cancelRun);
  connect(make("actionSweep", tr("Velocity &sweep…")), &QAction::triggered, this, [this] {
    SweepDialog* dlg = sweepDialog();
    dlg->show();
    dlg->raise();
  });
  connect(make("actionDesignStudy", tr("&Design study…")), &QAction::triggered, this, [this] {
    DesignStudyDialog* dlg = designStudyDialog();
    dlg->show();
    dlg->raise();
  });
  connect(make("actionSimulate", tr("Simulate in &MuJoCo…")), &QAction::triggered, this, [this] {
    SimulationDialog* dlg = simulationDialog();
    dlg->show();
    dlg->raise();
  });
  connect(make("actionExportCsv", tr("Trajectories as &CSV…")), &QAction::triggered, this, [this] {
    const QString p = QFileDialog::getSaveFileName(this, tr("Export samples"),
                                                   dialogFolder("exportFolder") + "/samples.csv",
                                                   tr("CSV (*.csv)"));
    rememberFolder("exportFolder", p);
    if (!p.isEmpty()) exportTrajectoriesCsv(p);
  });
  connect(make("actionExportJson", tr("Trajectories as &JSON (result file)…")), &QAction::triggered,
          this, [this] {
            const QString p = QFileDialog::getSaveFileName(
                this, tr("Export result"), dialogFolder("exportFolder") + "/result.json",
                tr("JSON (*.json)"));
            rememberFolder("exportFolder", p);
            if (!p.isEmpty()) exportTrajectoriesJson(p);
          });
  connect(make("actionExportRobotTrajectory", tr("Robot &trajectory (N steps, resampled)…")),
          &QAction::triggered, this, [this] {
            if (!last_.result) return;
            TrajectoryExportDialog dlg(last_.view.step_duration_s, resultIsStale(), this);
            if (dlg.exec() != QDialog::Accepted) return;
            const QString p = QFileDialog::getSaveFileName(
                this, tr("Export robot trajectory"),
                dialogFolder("exportFolder") + "/trajectory.csv", tr("CSV (*.csv)"));
            if (p.isEmpty()) return;
            rememberFolder("exportFolder", p);
            dlg.remember();
            exportRobotTrajectory(p, dlg.options());
          });
  for (const QString& fmt : {QStringLiteral("png"), QStringLiteral("svg"), QStringLiteral("pdf")}) {
    connect(make("actionExportCharts_" + fmt, tr("Every chart as %1…").arg(fmt.toUpper())),
            &QAction::triggered, this, [this, fmt] {
              const QString d = QFileDialog::getExistingDirectory(this, tr("Export charts into"),
                                                                  dialogFolder("exportFolder"));
              if (!d.isEmpty()) rememberFolder("exportFolder", d + "/.");
              if (!d.isEmpty()) exportCharts(d, fmt);
            });
  }
  connect(make("actionExportReport", tr("&Report (PDF)…")), &QAction::triggered, this, [this] {
    const QString p = QFileDialog::getSaveFileName(
        this, tr("Export report"), dialogFolder("exportFolder") + "/report.pdf", tr("PDF (*.pdf)"));
    rememberFolder("exportFolder", p);
    if (!p.isEmpty()) exportReport(p);
  });
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(action("actionNewStudyFromUrdf"));
  file->addAction(action("actionOpenStudy"));
  file->addAction(action("actionOpenUrdf"));
  recent_menu_ = file->addMenu(tr("Open &Recent"));
  recent_menu_->setObjectName("menuRecent");
  file->addSeparator();
  file->addAction(action("actionSave"));
  file->addAction(action("actionSaveAs"));
  file->addSeparator();
  QMenu* exp = file->addMenu(tr("&Export"));
  exp->addAction(action("actionExportCsv"));
  exp->addAction(action("actionExportJson"));
  exp->addAction(action("actionExportRobotTrajectory"));
  exp->addSeparator();
  exp->addAction(action("actionExportCharts_png"));
  exp->addAction(action("actionExportCharts_svg"));
  exp->addAction(action("actionExportCharts_pdf"));
  exp->addAction(action("actionExportReport"));
  file->addSeparator();
  file->addAction(action("actionQuit"));
  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  edit->addAction(action("actionUndo"));
  edit->addAction(action("actionRedo"));
  QMenu* run = menuBar()->addMenu(tr("&Run"));
  run->addAction(action("actionRun"));
  run->addAction(action("actionCancel"));
  run->addSeparator();
  run->addAction(action("actionSweep"));
  run->addAction(action("actionDesignStudy"));
  run->addSeparator();
  run->addAction(action("actionSimulate"));
  run->setToolTipsVisible(true);  // why Simulate is off
  QMenu* view = menuBar()->addMenu(tr("&View"));
  for (QDockWidget* d : findChildren<QDockWidget*>()) view->addAction(d->toggleViewAction());
  rebuildRecentMenu();
}

void MainWindow::updateActions() {
  const bool running = runner_->isRunning();
  const bool valid = editor_->isValid();
  action("actionRun")->setEnabled(valid && !running);
  action("actionRun")
      ->setToolTip(valid ? tr("Optimise the study (Ctrl+R)") : tr("The study has invalid fields"));
  action("actionCancel")->setEnabled(running);
  action("actionSweep")->setEnabled(valid);
  action("actionDesignStudy")->setEnabled(valid);
  action("actionSave")->setEnabled(valid);
  action("actionSaveAs")->setEnabled(valid);
  // Open stays enabled during a run: it asks whether to stop the run first.
  const bool have = last_.result != nullptr;
  for (const char* n : {"actionExportCsv", "actionExportJson", "actionExportRobotTrajectory",
                        "actionExportCharts_png", "actionExportCharts_svg",
                        "actionExportCharts_pdf", "actionExportReport"}) {
    action(n)->setEnabled(have);
  }
  // Simulate: the shown result's gait, in a build with MuJoCo.
  QAction* simulate = action("actionSimulate");
  const bool gait = have && !last_.view.empty();
  simulate->setEnabled(simulationAvailable() && gait);
  simulate->setToolTip(
      !simulationAvailable() ? tr("This build of GaitStudio has no MuJoCo (configured with "
                                  "GAITSTUDIO_WITH_MUJOCO=OFF)")
      : !gait ? tr("Optimise the study or open a result first: there is no gait to simulate")
              : tr("Walk the shown result in MuJoCo, an independent contact simulator"));
  run_label_->setText(running ? tr("running…") : QString());
  run_off_->setEnabled(!valid && !running);
  if (valid) {
    run_blocked_->hide();
  } else {
    const QString key = editor_->firstErrorKey();
    run_blocked_->setText(tr("Run is off: <a href=\"field\">%1</a>")
                              .arg(editor_->errors().value(key).toHtmlEscaped()));
    run_blocked_->setToolTip(tr("Click to go to the entry (%1)").arg(key));
    run_blocked_->show();
  }
}

void MainWindow::showWhyRunIsOff() {
  if (editor_->isValid()) return;
  const QString key = editor_->firstErrorKey();
  statusBar()->showMessage(tr("Cannot optimise: %1").arg(editor_->errors().value(key)));
  editor_->focusEntry(key);
}

void MainWindow::updateTitle() {
  setWindowTitle(tr("%1[*] — GaitStudio").arg(QFileInfo(doc_->path()).fileName()));
  setWindowModified(doc_->isModified());
}

QString MainWindow::dialogFolder(const QString& key) const {
  if (restore_settings_) {
    const QString last = QSettings().value(key).toString();
    if (!last.isEmpty() && QFileInfo(last).isDir()) return last;
  }
  return doc_->studyDir();
}

void MainWindow::rememberFolder(const QString& key, const QString& chosen_file) {
  if (chosen_file.isEmpty() || !restore_settings_) return;
  QSettings().setValue(key, QFileInfo(chosen_file).absolutePath());
}

void MainWindow::addRecent(const QString& path) {
  if (path.isEmpty()) return;
  recent_.removeAll(path);
  recent_.prepend(path);
  while (recent_.size() > kMaxRecent) recent_.removeLast();
  if (restore_settings_) QSettings().setValue("recentFiles", recent_);
  rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu() {
  if (!recent_menu_) return;
  recent_menu_->clear();
  for (const QString& p : recent_) {
    QAction* a = recent_menu_->addAction(QFileInfo(p).fileName() + "  —  " +
                                         QDir::toNativeSeparators(QFileInfo(p).absolutePath()));
    connect(a, &QAction::triggered, this, [this, p] { openDroppedOrChosen(p); });
  }
  recent_menu_->setEnabled(!recent_.isEmpty());
}

void MainWindow::showError(const QString& title, const QString& text) {
  last_error_ = text;
  statusBar()->showMessage(title + ": " + text);
  QMessageBox box(QMessageBox::Critical, title, text, QMessageBox::Ok, this);
  box.setObjectName("errorDialog");
  box.exec();
}

template <class F>
bool MainWindow::attempt(const QString& title, F&& f) {
  try {
    f();
    return true;
  } catch (const std::exception& e) {
    showError(title, QString::fromStdString(e.what()));
  }
  return false;
}

bool MainWindow::openDroppedOrChosen(const QString& path) {
  if (isUrdfFile(path)) return newStudyFromUrdf(path);
  return openStudy(path);
}

bool MainWindow::openSweep(const QString& path) {
  if (!stopRunBeforeOpening(QFileInfo(path).fileName(),
                            tr("The run's best point so far is dropped; the sweep file is shown "
                               "in the sweep dialog."))) {
    return false;
  }
  SweepDialog* dlg = sweepDialog();
  if (!attempt(tr("Cannot open the sweep"), [&] { dlg->openFile(path); })) return false;
  dlg->show();
  dlg->raise();
  statusBar()->showMessage(
      tr("Opened the sweep %1 in the sweep dialog; click a point to see its gait")
          .arg(QDir::toNativeSeparators(path)));
  return true;
}

bool MainWindow::openMap(const QString& path) {
  if (!stopRunBeforeOpening(QFileInfo(path).fileName(),
                            tr("The run's best point so far is dropped; the map file is shown "
                               "in the design study dialog."))) {
    return false;
  }
  DesignStudyDialog* dlg = designStudyDialog();
  if (!attempt(tr("Cannot open the map"), [&] { dlg->openFile(path); })) return false;
  dlg->show();
  dlg->raise();
  statusBar()->showMessage(
      tr("Opened the map %1 in the design study dialog; click a point to see its gait")
          .arg(QDir::toNativeSeparators(path)));
  return true;
}

SimulationDialog* MainWindow::simulationDialog() {
  if (!sim_) {
    sim_ = new SimulationDialog(runner_, this);
    sim_->setSubject(last_, resultIsStale());
  }
  return sim_;
}

DesignStudyDialog* MainWindow::designStudyDialog() {
  if (!design_) {
    design_ = new DesignStudyDialog(doc_, runner_, this);
    connect(design_, &DesignStudyDialog::pointOpened, this, &MainWindow::showOutcome);
  }
  return design_;
}

SweepDialog* MainWindow::sweepDialog() {
  if (!sweep_) {
    sweep_ = new SweepDialog(doc_, runner_, this);
    connect(sweep_, &SweepDialog::pointOpened, this, &MainWindow::showOutcome);
  }
  return sweep_;
}

bool MainWindow::openResult(const QString& path) {
  const QString name = QFileInfo(path).fileName();
  if (!stopRunBeforeOpening(name, tr("The run's best point so far is dropped; the result file "
                                     "is shown instead."))) {
    return false;
  }
  SolveOutcome o;
  if (!attempt(tr("Cannot open the result"), [&] {
        OpenedResult opened = openResultFile(path.toStdString());
        o.prepared = opened.prepared;
        o.result = std::make_shared<SolveResult>(std::move(opened.result));
        o.view = GaitViewData::from(*o.prepared, *o.result);
        o.basis_json = studyToJson(o.prepared->study());
        o.source =
            tr("result file %1").arg(QDir::toNativeSeparators(QFileInfo(path).absoluteFilePath()));
      })) {
    return false;
  }
  progress_->clear();
  showOutcome(o);
  statusBar()->showMessage(tr("Opened the result %1 (%2, %3); the study in the editor is unchanged")
                               .arg(QDir::toNativeSeparators(path),
                                    QString::fromStdString(o.view.model_name),
                                    QString::fromStdString(o.view.status)));
  return true;
}

bool MainWindow::maybeSave() {
  if (!doc_->isModified()) return true;
  QMessageBox box(QMessageBox::Question, tr("Unsaved study"),
                  tr("The study %1 has unsaved changes.").arg(QFileInfo(doc_->path()).fileName()),
                  QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, this);
  box.setObjectName("unsavedDialog");
  const int answer = box.exec();
  if (answer == QMessageBox::Cancel) return false;
  return answer != QMessageBox::Save || saveStudy();
}

bool MainWindow::stopRunBeforeOpening(const QString& what, const QString& consequence) {
  if (!runner_->isRunning()) return true;
  QMessageBox box(QMessageBox::Question, tr("A run is in progress"),
                  tr("A run of %1 is in progress. Stop it and open %2?")
                      .arg(QFileInfo(doc_->path()).fileName(), what),
                  QMessageBox::Yes | QMessageBox::No, this);
  box.setObjectName("runInProgressDialog");
  box.setInformativeText(consequence);
  box.button(QMessageBox::Yes)->setText(tr("Stop and open"));
  box.button(QMessageBox::No)->setText(tr("Keep running"));
  box.setDefaultButton(QMessageBox::No);
  // The run may end while the question is open (the dialog runs the event loop): then
  // cancel() and wait() below have nothing left to do.
  if (box.exec() != QMessageBox::Yes) return false;
  runner_->cancel();
  runner_->wait();  // hands the outcome over now, while its own study is still the document
  return true;
}

void MainWindow::clearResult() {
  last_ = SolveOutcome{};
  views_->clearResult();
  progress_->clear();
  if (sweep_) sweep_->clearResults();
  if (design_) design_->clearResults();
  if (sim_) sim_->clearResults();  // another study: its simulation is not of this one
  updateActions();
  updateResultBanner();
}

bool MainWindow::resultIsStale() const {
  if (!last_.result) return false;
  Study current = doc_->study();
  if (last_.sweep_point) current.problem.imposed_speed_mps = 0.0;  // the sweep's, not an edit
  return studyToJson(current) != last_.basis_json;
}

void MainWindow::updateResultBanner() {
  // The simulation dialog simulates the shown result, and says when its simulation is of
  // another (or of a result gone stale).
  if (sim_) sim_->setSubject(last_, resultIsStale());
  if (!last_.result) {
    result_banner_->hide();
    views_->setStaleNote({});
    return;
  }
  const QString source = last_.source.isEmpty() ? tr("a solve") : last_.source;
  if (resultIsStale()) {
    views_->setStaleNote(tr("Stale: not the study in the editor (%1)").arg(source));
    result_banner_->setText(
        tr("<b>Stale result</b> — the %1 answers another study than the editor's (edited "
           "since, another model, or another study's result file). <b>Optimise</b> (Ctrl+R) "
           "solves the editor's study.")
            .arg(source.toHtmlEscaped()));
    result_banner_->setStyleSheet(
        QStringLiteral("QLabel { background: #fbe3c4; color: #5a2d00; }"));
  } else {
    views_->setStaleNote({});
    result_banner_->setText(tr("Showing the result of the %1.").arg(source.toHtmlEscaped()));
    result_banner_->setStyleSheet(
        QStringLiteral("QLabel { background: #e6eef7; color: #1d2f45; }"));
  }
  result_banner_->show();
}

void MainWindow::showOpened() {
  if (!doc_->prepared().unsettledLimits().empty()) {
    // Opened so that they can be set: a run refuses until then, naming them.
    QStringList joints;
    for (const LimitIssue& i : doc_->prepared().unsettledLimits()) {
      if (!joints.contains(QString::fromStdString(i.joint)))
        joints << QString::fromStdString(i.joint);
    }
    statusBar()->showMessage(
        tr("Opened %1; before a run, set the limits the URDF leaves out or as placeholders: %2")
            .arg(QDir::toNativeSeparators(doc_->path()), joints.join(", ")));
  } else {
    statusBar()->showMessage(tr("Opened %1").arg(QDir::toNativeSeparators(doc_->path())));
  }
}

bool MainWindow::openStudy(const QString& path) {
  // File ▸ Open takes the CLI's result and sweep files too.
  const QString format = jsonFormat(path);
  if (format == QLatin1String("gaitstudio.result")) return openResult(path);
  if (format == QLatin1String("gaitstudio.sweep")) return openSweep(path);
  if (format == QLatin1String("gaitstudio.map")) return openMap(path);
  // Never swap the document under a running worker: the run is stopped first, or the open
  // does not happen. (The worker holds its own copy of the study, but its outcome would land
  // on the new study's views.)
  if (!stopRunBeforeOpening(
          QFileInfo(path).fileName(),
          tr("The run's best point so far belongs to the current study; the study you open starts "
             "without a result."))) {
    return false;
  }
  if (!maybeSave()) return false;
  return loadStudy(path);
}

bool MainWindow::loadStudy(const QString& path) {
  if (!attempt(tr("Cannot open the study"), [&] { doc_->load(path); })) return false;
  clearResult();
  if (restore_settings_) QSettings().setValue("lastStudy", doc_->path());
  showOpened();
  return true;
}

bool MainWindow::newStudyFromUrdf(const QString& urdf_path) {
  // A run in progress is asked about first, as for any open: declined, nothing else happens.
  if (!stopRunBeforeOpening(QFileInfo(urdf_path).fileName(),
                            tr("The run's best point so far belongs to the current study; the new "
                               "study starts without a "
                               "result."))) {
    return false;
  }
  NewStudy made;
  if (!attempt(tr("Cannot make a study for the URDF"),
               [&] { made = newStudyForUrdf(urdf_path.toStdString()); }))
    return false;
  // What was found, as init prints it; the details hold the whole analysis.
  QStringList legs;
  for (const auto& leg : made.report.legs) legs << QString::fromStdString(leg.side);
  QString ready;
  if (made.unsettled.empty()) {
    ready = tr("Every leg joint has its limits: the study can run as it is.");
  } else {
    QStringList joints;
    for (const LimitIssue& i : made.unsettled) {
      if (!joints.contains(QString::fromStdString(i.joint)))
        joints << QString::fromStdString(i.joint);
    }
    ready = tr("Before a run, set the limits the URDF leaves out or as placeholders: %1.")
                .arg(joints.join(", "));
  }
  // What was found: a summary line, and the whole analysis in columns as init prints it.
  QDialog box(this);
  box.setObjectName("newStudyDialog");
  box.setWindowTitle(tr("New study from URDF"));
  auto* summary = new QLabel(tr("<b>%1</b>: two six-joint legs from '%2', %3 other joints locked, "
                                "%4 warnings. Leg length %5 m; "
                                "the paper's study scaled by %6.<br>%7 Save the study to open it.")
                                 .arg(QString::fromStdString(made.robot_name).toHtmlEscaped(),
                                      QString::fromStdString(made.report.trunk).toHtmlEscaped())
                                 .arg(made.report.locked.size())
                                 .arg(made.report.warnings.size())
                                 .arg(made.report.leg_length_m, 0, 'f', 3)
                                 .arg(made.scaled.scale, 0, 'f', 3)
                                 .arg(ready.toHtmlEscaped()),
                             &box);
  summary->setObjectName("summary");
  summary->setWordWrap(true);
  auto* details = new QPlainTextEdit(QString::fromStdString(made.describe()), &box);
  details->setObjectName("analysis");
  details->setReadOnly(true);
  details->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  details->setLineWrapMode(QPlainTextEdit::NoWrap);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Save | QDialogButtonBox::Cancel, &box);
  buttons->button(QDialogButtonBox::Save)->setText(tr("Save Study…"));
  connect(buttons, &QDialogButtonBox::accepted, &box, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, &box, &QDialog::reject);
  auto* layout = new QVBoxLayout(&box);
  layout->addWidget(summary);
  layout->addWidget(details, 1);
  layout->addWidget(buttons);
  box.resize(920, 560);
  if (box.exec() != QDialog::Accepted) return false;
  const QString dir = doc_->path().isEmpty() ? QDir::currentPath() : doc_->studyDir();
  const QString path = QFileDialog::getSaveFileName(
      this, tr("Save the new study as"), dir + "/" + QString::fromStdString(made.defaultFileName()),
      tr("Studies (*.json)"));
  if (path.isEmpty()) return false;
  if (!maybeSave()) return false;
  // Written with its paths relative to its own folder, as init writes it.
  Study s = made.scaled.study;
  const QDir study_dir = QFileInfo(path).absoluteDir();
  s.urdf_path = study_dir.relativeFilePath(QString::fromStdString(s.urdf_path)).toStdString();
  for (std::string& d : s.package_paths)
    d = study_dir.relativeFilePath(QString::fromStdString(d)).toStdString();
  if (!attempt(tr("Cannot save the study"),
               [&] { saveStudyFile(s, QFileInfo(path).absoluteFilePath().toStdString()); }))
    return false;
  return loadStudy(path);
}

bool MainWindow::openUrdf(const QString& path) {
  if (!stopRunBeforeOpening(QFileInfo(path).fileName(),
                            tr("The run's best point so far stays shown, as a cancelled run of the "
                               "current model."))) {
    return false;
  }
  const std::size_t overrides = doc_->study().joints.size();
  QStringList dropped;
  if (!attempt(tr("Cannot open the URDF"), [&] { dropped = doc_->replaceModel(path); }))
    return false;
  // The sweep's points were solved for the old model: they go. The shown result stays,
  // marked stale by the banner (its study is not the document's any more).
  if (sweep_) sweep_->clearResults();
  if (design_) design_->clearResults();
  updateResultBanner();
  const std::size_t kept = doc_->study().joints.size();
  QString overrides_text;
  if (overrides == 0) {
    overrides_text = tr("the initial guess was cleared");
  } else if (dropped.isEmpty()) {
    overrides_text = tr("the joint overrides of all %1 joints were kept (same names); the "
                        "initial guess was cleared")
                         .arg(kept);
  } else {
    overrides_text = tr("joint overrides kept for %1 joints, dropped for %2 (%3: not on the "
                        "new model's legs, or outside its limits); the initial guess was cleared")
                         .arg(kept)
                         .arg(dropped.size())
                         .arg(dropped.join(", "));
  }
  statusBar()->showMessage(
      tr("Model %1 loaded; %2").arg(QDir::toNativeSeparators(path), overrides_text));
  return true;
}

bool MainWindow::saveStudy() {
  return saveStudyAs(doc_->path());
}

bool MainWindow::saveStudyAs(const QString& path) {
  if (!editor_->isValid()) {
    showError(tr("Cannot save the study"),
              tr("Some fields are invalid: %1").arg(editor_->errors().keys().join(", ")));
    return false;
  }
  if (!attempt(tr("Cannot save the study"), [&] { doc_->save(path); })) return false;
  if (restore_settings_) QSettings().setValue("lastStudy", doc_->path());
  statusBar()->showMessage(tr("Saved %1").arg(QDir::toNativeSeparators(doc_->path())));
  return true;
}

bool MainWindow::startOptimise() {
  if (runner_->isRunning()) return false;
  if (!editor_->isValid()) {
    showWhyRunIsOff();
    return false;
  }
  progress_->clear();
  progress_->setStatus(tr("Preparing %1…").arg(QFileInfo(doc_->path()).fileName()));
  if (!runner_->startSolve(doc_->study(), doc_->studyDir(), std::nullopt,
                           QFileInfo(doc_->path()).fileName()))
    return false;
  statusBar()->showMessage(tr("Optimising…"));
  updateActions();
  return true;
}

void MainWindow::cancelRun() {
  if (!runner_->isRunning()) return;
  runner_->cancel();
  statusBar()->showMessage(tr("Cancelling…"));
}

QString MainWindow::describe(const SolveOutcome& o) const {
  if (!o.result) return tr("Failed: %1").arg(o.error);
  const GaitViewData& v = o.view;
  const QString figures = tr("J_Γ %1, half step %2 m, speed %3 m/s, %4 iterations, %5 s")
                              .arg(v.cost_J, 0, 'g', 7)
                              .arg(v.half_step_length_m, 0, 'f', 4)
                              .arg(v.speed_mps, 0, 'f', 4)
                              .arg(v.iterations)
                              .arg(v.wall_time_s, 0, 'f', 2);
  switch (o.result->status) {
    case SolveStatus::Converged: return tr("Converged: %1").arg(figures);
    case SolveStatus::Infeasible:
      return tr("Infeasible (%1)").arg(QString::fromStdString(v.message));
    case SolveStatus::IterationLimit:
      return tr("Iteration limit (%1)").arg(QString::fromStdString(v.message));
    case SolveStatus::Cancelled:
      return tr("Cancelled; showing the best point so far: %1").arg(figures);
    case SolveStatus::Failed: return tr("Failed: %1").arg(QString::fromStdString(v.message));
  }
  return {};
}

void MainWindow::onSolveFinished(const SolveOutcome& outcome) {
  const QString text = describe(outcome);
  progress_->setStatus(text);
  statusBar()->showMessage(text);
  if (!outcome.result) {
    updateActions();
    if (!closing_) showError(tr("The run failed"), outcome.error);
    Q_EMIT runFinished(outcome);
    return;
  }
  if (closing_) {  // the window is going: nothing to show
    Q_EMIT runFinished(outcome);
    return;
  }
  history_->add(outcome);
  showOutcome(outcome);
  updateActions();
  if (outcome.result->status == SolveStatus::Failed && !closing_) {
    showError(tr("The solver failed"), QString::fromStdString(outcome.result->message));
  }
  Q_EMIT runFinished(outcome);
}

void MainWindow::showOutcome(const SolveOutcome& outcome) {
  if (!outcome.result) return;
  last_ = outcome;
  updateResultBanner();
  try {
    views_->setModel(*outcome.prepared);
  } catch (const std::exception& e) {  // the 3D tab says why; the charts still show the result
    statusBar()->showMessage(tr("3D view: %1").arg(QString::fromStdString(e.what())));
  }
  try {
    views_->setResult(outcome.view);
  } catch (const std::exception& e) {  // never into Qt's event loop
    showError(tr("Cannot show the result"), QString::fromStdString(e.what()));
  }
  // A sweep point is opened to see what limits that speed: the time cursor goes to where its
  // first limit with a time (the half step's own rows, impact and take-off, have none) is
  // worst.
  if (outcome.sweep_point) {
    for (const GaitViewData::Limit& l : outcome.view.what_limits) {
      if (!std::isfinite(l.time_s)) continue;
      views_->setTime(l.time_s);
      break;
    }
  }
  updateActions();
}

bool MainWindow::exportTrajectoriesCsv(const QString& path) {
  if (!last_.result) return false;
  const SolveOutcome o = last_;  // a copy: a run may end while this runs
  if (!attempt(tr("Cannot export the samples"), [&] {
        writeFileAtomically(path.toStdString(), samplesToCsv(*o.prepared, *o.result));
      })) {
    return false;
  }
  statusBar()->showMessage(tr("Wrote %1").arg(QDir::toNativeSeparators(path)));
  return true;
}

bool MainWindow::exportTrajectoriesJson(const QString& path) {
  if (!last_.result) return false;
  const SolveOutcome o = last_;
  if (!attempt(tr("Cannot export the result"), [&] {
        writeFileAtomically(path.toStdString(), resultToJson(*o.prepared, *o.result));
      })) {
    return false;
  }
  statusBar()->showMessage(tr("Wrote %1").arg(QDir::toNativeSeparators(path)));
  return true;
}

bool MainWindow::exportRobotTrajectory(const QString& path,
                                       const TrajectoryExportOptions& options) {
  if (!last_.result) return false;
  const SolveOutcome o = last_;
  if (!attempt(tr("Cannot export the robot trajectory"), [&] {
        writeFileAtomically(path.toStdString(),
                            trajectoryCsv(exportTrajectory(*o.prepared, *o.result, options)));
      })) {
    return false;
  }
  statusBar()->showMessage(tr("Wrote %1: %2 steps at %3 Hz")
                               .arg(QDir::toNativeSeparators(path))
                               .arg(options.steps)
                               .arg(options.rate_Hz, 0, 'g', 6));
  return true;
}

bool MainWindow::exportCharts(const QString& dir, const QString& format) {
  if (!last_.result) return false;
  return attempt(tr("Cannot export the charts"), [&] {
    const QStringList files = views_->exportCharts(dir, format);
    statusBar()->showMessage(
        tr("Wrote %1 charts into %2").arg(files.size()).arg(QDir::toNativeSeparators(dir)));
  });
}

bool MainWindow::exportReport(const QString& path) {
  if (!last_.result) return false;
  const SolveOutcome o = last_;
  if (!attempt(tr("Cannot export the report"),
               [&] { views_->exportReport(path, *o.prepared, o.view); }))
    return false;
  statusBar()->showMessage(tr("Wrote %1").arg(QDir::toNativeSeparators(path)));
  return true;
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!maybeSave()) {
    event->ignore();
    return;
  }
  // A run in flight is cancelled and its thread joined before the window goes.
  closing_ = true;
  runner_->cancel();
  runner_->wait();
  if (restore_settings_) {
    QSettings s;
    s.setValue("geometry", saveGeometry());
    s.setValue("windowState", saveState());
    s.setValue("lastStudy", doc_->path());
  }
  event->accept();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  const QList<QUrl> urls = event->mimeData()->urls();
  if (urls.size() == 1 && urls[0].isLocalFile() &&
      (isStudyFile(urls[0].toLocalFile()) || isUrdfFile(urls[0].toLocalFile()))) {
    event->acceptProposedAction();
  }
}

void MainWindow::dropEvent(QDropEvent* event) {
  const QList<QUrl> urls = event->mimeData()->urls();
  if (urls.size() != 1 || !urls[0].isLocalFile()) return;
  event->acceptProposedAction();
  openDroppedOrChosen(urls[0].toLocalFile());
}

}  // namespace gs::ui
