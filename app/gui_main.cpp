// gaitstudio: the desktop app. `gaitstudio [STUDY.json]` opens the study (default: the last
// one, else the bundled paper study).

#include <QApplication>
#include <QCommandLineParser>
#include <QMessageBox>

#include <cstdio>
#include <exception>

#include "ui/widgets/main_window.hpp"

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QApplication::setOrganizationName("GaitStudio");
  QApplication::setApplicationName("GaitStudio");
  QApplication::setApplicationVersion(GAITSTUDIO_VERSION);
  QCommandLineParser parser;
  parser.setApplicationDescription("Optimal walking gaits of 3D bipeds");
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument(
      "study", "Study file to open (default: the last one, else the bundled paper study)");
  QCommandLineOption fresh("fresh", "Ignore the saved window layout, recent files and last study");
  parser.addOption(fresh);
  parser.process(app);
  gs::ui::MainWindow::Options options;
  if (!parser.positionalArguments().isEmpty())
    options.study_path = parser.positionalArguments().first();
  options.restore_settings = !parser.isSet(fresh);
  try {
    gs::ui::MainWindow window(options);
    window.show();
    return app.exec();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gaitstudio: %s\n", e.what());
    QMessageBox::critical(nullptr, "GaitStudio", QString::fromStdString(e.what()));
    return 2;
  }
}
