#pragma once
// The study being edited in the app: the engine's Study, the file it came from, the model it
// names (loaded once, with its meshes), and an undo stack of edits. The document's study is
// always one the engine accepts: an edit the engine refuses is not applied, and its message
// (naming the key path) is returned to the editor, which shows it next to the field.

#include <QObject>
#include <QString>
#include <QStringList>
#include <QUndoStack>

#include <functional>
#include <memory>

#include "io/study.hpp"
#include "run/prepared_study.hpp"

namespace gs::ui {

class StudyDocument : public QObject {
  Q_OBJECT
 public:
  explicit StudyDocument(QObject* parent = nullptr);
  ~StudyDocument() override;

  /// Loads a study file and the model it names (URDF and meshes), prepared to be edited: a
  /// study whose URDF has placeholder leg limits opens, so that they can be set here (a run
  /// refuses until they are; prepared().unsettledLimits()). Throws
  /// std::invalid_argument naming the file and what is wrong; the document is then unchanged.
  void load(const QString& study_path);
  /// Saves atomically (temporary file + rename). Throws naming the path; on success the
  /// document's path becomes `study_path` and the undo stack is marked clean.
  void save(const QString& study_path);
  /// Points the study at another URDF (stored as an absolute path), loading and checking it
  /// first. Joint overrides are kept for the joints of the same name on the new model's
  /// chain; the initial guess is cleared. Returns the joints whose overrides were dropped
  /// (no such joint, or limits the new model refuses). Throws naming the URDF and what is
  /// wrong; the document is then unchanged.
  QStringList replaceModel(const QString& urdf_path);

  /// The study being edited; its model path is absolute (save() writes it relative to the
  /// study file's folder).
  const Study& study() const { return study_; }
  /// The model as loaded for this study (chain joint names, URDF limits, mesh check).
  const PreparedStudy& prepared() const { return *prepared_; }
  std::shared_ptr<const PreparedStudy> preparedShared() const { return prepared_; }
  const QString& path() const { return path_; }
  /// The folder relative model paths are resolved against (the study file's folder).
  QString studyDir() const;
  bool isModified() const { return !undo_.isClean(); }
  QUndoStack* undoStack() { return &undo_; }

  /// Checks `candidate` as the engine would before a run (the study file's rules, the joint
  /// overrides against this model's chain, the problem's own checks), without the file
  /// system. Returns the message without its source prefix, empty if the engine accepts it.
  QString check(const Study& candidate) const;
  /// Applies `change` to a copy of the study; if the engine accepts the copy, pushes it as an
  /// undoable edit (consecutive edits with the same `key` merge into one undo step) and
  /// returns an empty string; otherwise returns the engine's message and changes nothing.
  QString edit(const QString& key, const QString& description,
               const std::function<void(Study&)>& change);

  /// Replaces the study outright (used by undo/redo).
  void setStudyFromUndo(const Study& s);

 Q_SIGNALS:
  void studyChanged();  ///< any change: edit, undo, redo, load, model replaced
  void pathChanged(const QString& path);
  void modifiedChanged(bool modified);
  /// Undo or redo went back to a model that can no longer be loaded (its files changed).
  void modelProblem(const QString& message);

 private:
  Study study_;
  QString path_;
  std::shared_ptr<const PreparedStudy> prepared_;
  QUndoStack undo_;
};

}  // namespace gs::ui
