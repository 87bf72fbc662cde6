#pragma once
// Helpers for the widget tests: a private settings scope, study files in a temporary
// folder, and an answerer for modal dialogs (it records each dialog's text and presses a
// button, so the real dialog code runs).

#include <QAbstractButton>
#include <QApplication>
#include <QFile>
#include <QMessageBox>
#include <QSettings>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTimer>

#include <nlohmann/json.hpp>

#include <fstream>
#include <string>

namespace gs::ui::test {

using json = nlohmann::json;

/// QSettings of the tests go to a temporary folder, never the user's.
inline void isolateSettings(const QTemporaryDir& dir) {
  QStandardPaths::setTestModeEnabled(true);
  QSettings::setDefaultFormat(QSettings::IniFormat);
  QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, dir.path());
  QCoreApplication::setOrganizationName("GaitStudioTest");
  QCoreApplication::setApplicationName("GaitStudioTest");
  QSettings().clear();
}

inline json paperStudyJson() {
  std::ifstream in(std::string(GAITSTUDIO_RESOURCES_DIR) + "/studies/spejbl-paper.json");
  json j = json::parse(in);
  j["model"]["urdf"] = std::string(GAITSTUDIO_SPEJBL_URDF);
  return j;
}

/// A study that solves in a fraction of a second (fewer samples).
inline json fastStudyJson() {
  json j = paperStudyJson();
  j["timing"]["samples"] = 20;
  return j;
}

inline QString writeText(const QString& path, const std::string& text) {
  QFile f(path);
  if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate)) qFatal("cannot write %s", qPrintable(path));
  f.write(text.data(), static_cast<qint64>(text.size()));
  return path;
}
inline QString writeStudy(const QString& path, const json& j) { return writeText(path, j.dump(2)); }

/// Opens the main window's sweep dialog, sets the range and starts the sweep; null on failure.
template <class Window, class Dialog>
Dialog* startSweep(Window& w, double from_mps, double to_mps, double step_mps) {
  w.action("actionSweep")->trigger();
  auto* dlg = w.template findChild<Dialog*>();
  if (!dlg) return nullptr;
  dlg->setRange(from_mps, to_mps, step_mps);
  return dlg->start() ? dlg : nullptr;
}

/// Answers every modal message box that appears while it lives: records its title and text,
/// then presses `button`.
class DialogAnswerer : public QObject {
 public:
  explicit DialogAnswerer(QMessageBox::StandardButton button = QMessageBox::Ok) : button_(button) {
    timer_.setInterval(5);
    QObject::connect(&timer_, &QTimer::timeout, this, [this] {
      auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
      if (!box) return;
      titles << box->windowTitle();
      texts << box->text();
      QAbstractButton* b = box->button(button_);
      if (b) {
        b->click();
      } else {
        box->reject();
      }
    });
    timer_.start();
  }
  QStringList titles, texts;

 private:
  QMessageBox::StandardButton button_;
  QTimer timer_;
};

}  // namespace gs::ui::test
