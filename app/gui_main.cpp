// gaitstudio: the desktop app. `gaitstudio [STUDY.json]` opens the study (default: the last
// one, else the bundled paper study). The command line is read before Qt's GUI starts, so
// --help, --version and a mistake in the options work without a display.

#include <QApplication>
#include <QCommandLineParser>
#include <QMessageBox>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>

#include "ui/widgets/main_window.hpp"

namespace {

/// Whether Qt can open a window: a display, a Wayland socket, or a platform chosen by hand
/// (QT_QPA_PLATFORM, -platform: offscreen, vnc, ...).
bool haveAPlatform(int argc, char** argv) {
  for (const char* v : {"DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"}) {
    const char* s = std::getenv(v);
    if (s && *s) return true;
  }
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "-platform") == 0 || std::strcmp(argv[i], "--platform") == 0)
      return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  QCoreApplication::setOrganizationName("GaitStudio");
  QCoreApplication::setApplicationName("GaitStudio");
  QCoreApplication::setApplicationVersion(GAITSTUDIO_VERSION);
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "Optimal walking gaits of 3D bipeds: edit a study, solve it, read what limits the gait.\n"
      "Without a display, use xvfb-run, or gaitstudio-cli for the same engine headless.");
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument(
      "study", "Study file to open (default: the last one, else the bundled paper study)",
      "[study]");
  QCommandLineOption fresh("fresh", "Ignore the saved window layout, recent files and last study");
  parser.addOption(fresh);
  // --help and --version need no display: answered by a QCoreApplication (which names the
  // program in the usage line) before any GUI starts.
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    if (std::strcmp(a, "--") == 0) break;
    if (std::strcmp(a, "-h") == 0 || std::strcmp(a, "--help") == 0 ||
        std::strcmp(a, "--help-all") == 0 || std::strcmp(a, "-v") == 0 ||
        std::strcmp(a, "--version") == 0) {
      QCoreApplication core(argc, argv);
      parser.process(core);  // prints and exits with status 0
      return 0;
    }
  }
  if (!haveAPlatform(argc, argv)) {
    std::fprintf(stderr,
                 "gaitstudio: no display (DISPLAY and WAYLAND_DISPLAY are unset), so the app "
                 "cannot open a window; run it under xvfb-run, or use gaitstudio-cli\n");
    return 2;
  }

  QApplication app(argc, argv);  // takes Qt's own options (-platform, -style, -session, …) out
  if (!parser.parse(QCoreApplication::arguments())) {
    std::fprintf(stderr, "gaitstudio: %s (see gaitstudio --help)\n",
                 qPrintable(parser.errorText()));
    return 2;
  }
  if (parser.positionalArguments().size() > 1) {
    std::fprintf(stderr, "gaitstudio: one study at most; got %lld (see gaitstudio --help)\n",
                 static_cast<long long>(parser.positionalArguments().size()));
    return 2;
  }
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
