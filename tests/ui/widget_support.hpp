#pragma once
// Helpers for the widget tests: a private settings scope, study files in a temporary
// folder, and an answerer for modal dialogs (it records each dialog's text and presses a
// button, so the real dialog code runs).

#include <QAbstractButton>
#include <QApplication>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFile>
#include <QFileDialog>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QMimeData>
#include <QPushButton>
#include <QSettings>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <QUrl>

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>

#include <sys/mount.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include "ui/widgets/main_window.hpp"

namespace gs::ui::test {

using json = nlohmann::json;

/// A main window on `study` (the paper study when empty) that ignores saved settings.
inline MainWindow::Options fresh(const QString& study = {}) {
  MainWindow::Options o;
  o.study_path = study;
  o.restore_settings = false;
  return o;
}

/// Types `text` into a line edit as a user would (select all, then keys).
/// Drops the file at `path` onto the window as a file manager would: the drag must be
/// accepted (a failed check is recorded; the caller tests QTest::currentTestFailed()).
inline void dropFile(MainWindow& w, const QString& path) {
  QMimeData mime;
  mime.setUrls({QUrl::fromLocalFile(path)});
  QDragEnterEvent enter(QPoint(10, 10), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(&w, &enter);
  QVERIFY(enter.isAccepted());
  QDropEvent drop(QPointF(10, 10), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(&w, &drop);
}

inline void typeInto(QLineEdit* e, const QString& text) {
  QVERIFY(e);
  e->setFocus();
  e->selectAll();
  QTest::keyClick(e, Qt::Key_Backspace);
  QTest::keyClicks(e, text);
}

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
  if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate))
    qFatal("cannot write %s", qPrintable(path));
  f.write(text.data(), static_cast<qint64>(text.size()));
  return path;
}
inline QString writeStudy(const QString& path, const json& j) {
  return writeText(path, j.dump(2));
}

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
/// then presses `button` (or, given a list, the n-th button for the n-th box, the last one
/// for every box after that).
class DialogAnswerer : public QObject {
 public:
  explicit DialogAnswerer(QMessageBox::StandardButton button = QMessageBox::Ok)
      : DialogAnswerer(QList{button}) {}
  explicit DialogAnswerer(QList<QMessageBox::StandardButton> buttons)
      : buttons_(std::move(buttons)) {
    timer_.setInterval(5);
    QObject::connect(&timer_, &QTimer::timeout, this, [this] {
      auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
      if (!box) return;
      const QMessageBox::StandardButton button =
          buttons_.value(std::min<qsizetype>(titles.size(), buttons_.size() - 1));
      titles << box->windowTitle();
      texts << box->text();
      QAbstractButton* b = box->button(button);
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
  QList<QMessageBox::StandardButton> buttons_;
  QTimer timer_;
};

/// Answers every modal QDialog named `name` that appears while it lives by clicking `button`
/// in its QDialogButtonBox; records the text of its QLabel named "summary".
class ButtonBoxAnswerer : public QObject {
 public:
  ButtonBoxAnswerer(QString name, QDialogButtonBox::StandardButton button)
      : name_(std::move(name)), button_(button) {
    timer_.setInterval(5);
    QObject::connect(&timer_, &QTimer::timeout, this, [this] {
      auto* dlg = qobject_cast<QDialog*>(QApplication::activeModalWidget());
      if (!dlg || dlg->objectName() != name_) return;
      auto* label = dlg->findChild<QLabel*>("summary");
      summaries << (label ? label->text() : QString());
      auto* box = dlg->findChild<QDialogButtonBox*>();
      if (box && box->button(button_)) {
        box->button(button_)->click();
      } else {
        dlg->reject();
      }
    });
    timer_.start();
  }
  QStringList summaries;

 private:
  QString name_;
  QDialogButtonBox::StandardButton button_;
  QTimer timer_;
};

/// Answers every modal file dialog that appears while it lives with `path` (as if typed into
/// its file name box and accepted), so the menus' own file-dialog code runs.
class FileDialogAnswerer : public QObject {
 public:
  explicit FileDialogAnswerer(QString path) : path_(std::move(path)) {
    timer_.setInterval(5);
    QObject::connect(&timer_, &QTimer::timeout, this, [this] {
      auto* dlg = qobject_cast<QFileDialog*>(QApplication::activeModalWidget());
      if (!dlg) return;
      ++answered;
      dlg->selectFile(path_);
      static_cast<QDialog*>(dlg)->accept();  // public in QDialog; runs QFileDialog::accept
    });
    timer_.start();
  }
  int answered = 0;

 private:
  QString path_;
  QTimer timer_;
};

/// The entries of `dir`, hidden ones included (a leftover temporary file starts with a dot).
inline QStringList folderListing(const QString& dir) {
  return QDir(dir).entryList(QDir::AllEntries | QDir::Hidden | QDir::System | QDir::NoDotAndDotDot,
                             QDir::Name);
}

/// A small tmpfs mounted on a folder for the lifetime of this object: a read-only folder
/// (root ignores file permissions, so chmod cannot make one) or a nearly full disk. Needs
/// root and CAP_SYS_ADMIN; without them ok() is false and why() says what is missing (the
/// test then skips, saying so). Unmounted in the destructor, also when the test fails.
class TmpfsMount {
 public:
  /// `size`: tmpfs's size option ("64k", "4m").
  TmpfsMount(const QString& dir, const QString& size) : dir_(QDir(dir).absolutePath()) {
    if (!QDir().mkpath(dir_)) {
      why_ = QStringLiteral("cannot create the mount point %1").arg(dir_);
      return;
    }
    if (::geteuid() != 0) {
      why_ =
          QStringLiteral("mounting a tmpfs needs root (this test runs as uid %1)").arg(::geteuid());
      return;
    }
    const QByteArray options = "size=" + size.toLatin1() + ",mode=0755";
    if (::mount("tmpfs", QFile::encodeName(dir_).constData(), "tmpfs", MS_NOSUID | MS_NODEV,
                options.constData()) != 0) {
      why_ = QStringLiteral("mount -t tmpfs -o %1 tmpfs %2 failed: %3 (needs CAP_SYS_ADMIN)")
                 .arg(QString::fromLatin1(options), dir_,
                      QString::fromLocal8Bit(std::strerror(errno)));
      return;
    }
    mounted_ = true;
  }
  ~TmpfsMount() {
    if (!mounted_) return;
    const QByteArray d = QFile::encodeName(dir_);
    if (::umount2(d.constData(), 0) != 0)
      ::umount2(d.constData(), MNT_DETACH);  // busy: detach lazily
  }
  TmpfsMount(const TmpfsMount&) = delete;
  TmpfsMount& operator=(const TmpfsMount&) = delete;

  bool ok() const { return mounted_; }
  const QString& why() const { return why_; }
  const QString& path() const { return dir_; }

  /// Remounts the file system read-only (what is on it stays readable).
  bool remountReadOnly() {
    if (::mount("tmpfs", QFile::encodeName(dir_).constData(), "tmpfs",
                MS_REMOUNT | MS_RDONLY | MS_NOSUID | MS_NODEV, nullptr) != 0) {
      why_ = QStringLiteral("remounting %1 read-only failed: %2")
                 .arg(dir_, QString::fromLocal8Bit(std::strerror(errno)));
      return false;
    }
    return true;
  }
  /// Free bytes on the file system.
  qint64 freeBytes() const {
    struct statvfs st {};
    if (::statvfs(QFile::encodeName(dir_).constData(), &st) != 0) return -1;
    return static_cast<qint64>(st.f_bavail) * static_cast<qint64>(st.f_frsize);
  }
  /// Writes `filler.bin` until exactly `leave_bytes` (a multiple of the page size) are free.
  bool fillLeaving(qint64 leave_bytes) {
    QFile f(dir_ + "/filler.bin");
    if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate)) return false;
    const QByteArray chunk(4096, 'x');
    while (freeBytes() > leave_bytes) {
      if (f.write(chunk) != chunk.size() || !f.flush()) return false;
    }
    f.close();
    return freeBytes() == leave_bytes;
  }

 private:
  QString dir_;
  QString why_;
  bool mounted_ = false;
};

}  // namespace gs::ui::test
