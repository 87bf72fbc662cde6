// gaitstudio: the desktop app. `gaitstudio [STUDY.json]` opens the study (default: the last
// one, else the bundled paper study). The command line is read before Qt's GUI starts, so
// --help, --version and a mistake in the options work without a display.

#include <QApplication>
#include <QCommandLineParser>
#include <QMessageBox>
#include <QStringList>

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
  const QCommandLineOption help = parser.addHelpOption();
  const QCommandLineOption version = parser.addVersionOption();
  parser.addPositionalArgument(
      "study", "Study file to open (default: the last one, else the bundled paper study)",
      "[study]");
  QCommandLineOption fresh("fresh", "Ignore the saved window layout, recent files and last study");
  parser.addOption(fresh);
  // Qt's own options (-platform, -style, ...) are taken out by QApplication; keep them out of
  // this early parse.
  QStringList args;
  for (int i = 0; i < argc; ++i) {
    const QString a = QString::fromLocal8Bit(argv[i]);
    if (i > 0 && (a == "-platform" || a == "-style" || a == "-display" || a == "-qwindowgeometry" ||
                  a == "-platformtheme")) {
      ++i;  // and its value
      continue;
    }
    args << a;
  }
  if (!parser.parse(args)) {
    std::fprintf(stderr, "gaitstudio: %s (see gaitstudio --help)\n",
                 qPrintable(parser.errorText()));
    return 2;
  }
  if (parser.isSet(help)) {
    std::fputs(qPrintable(parser.helpText()), stdout);
    return 0;
  }
  if (parser.isSet(version)) {
    std::printf("gaitstudio %s\n", GAITSTUDIO_VERSION);
    return 0;
  }
  if (parser.positionalArguments().size() > 1) {
    std::fprintf(stderr, "gaitstudio: one study at most; got %lld (see gaitstudio --help)\n",
                 static_cast<long long>(parser.positionalArguments().size()));
    return 2;
  }
  if (!haveAPlatform(argc, argv)) {
    std::fprintf(stderr,
                 "gaitstudio: no display (DISPLAY and WAYLAND_DISPLAY are unset), so the app "
                 "cannot open a window; run it under xvfb-run, or use gaitstudio-cli\n");
    return 2;
  }

  QApplication app(argc, argv);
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
