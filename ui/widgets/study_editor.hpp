#pragma once
// The study editor (a dock): timing, speed, contact, geometry, solver settings, a per-joint
// table of limits and the locked joints' postures. Every field validates as it is typed: a
// value the engine accepts becomes an undoable edit of the StudyDocument; one it refuses stays
// in the field, marked, with the engine's reason next to it, and the editor reports itself
// invalid (the app disables Run).

#include <QHash>
#include <QList>
#include <QWidget>

#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "ui/core/units.hpp"

class QFormLayout;
class QLabel;
class QLineEdit;
class QCheckBox;
class QGroupBox;
class QTableWidget;
class QTableWidgetItem;
class QComboBox;

namespace gs {
struct Study;
}

namespace gs::ui {

class StudyDocument;

class StudyEditor : public QWidget {
  Q_OBJECT
 public:
  explicit StudyEditor(StudyDocument* doc, QWidget* parent = nullptr);

  /// True when every field holds a value the engine accepts.
  bool isValid() const { return errors_.isEmpty(); }
  /// Field keys with their current messages (key: the study file's key path, e.g.
  /// "$.contact.friction_coefficient", or "$.joints.<joint>.<limit>").
  const QHash<QString, QString>& errors() const { return errors_; }
  /// The editor of a field by key (for tests and keyboard focus); null if none.
  QLineEdit* field(const QString& key) const;
  /// The message label next to a field; null if none.
  QLabel* messageLabel(const QString& key) const;
  /// A setting's name in words: the form's label ("Friction μ"), "r_knee velocity limit" for
  /// a joint cell, "waist_yaw posture" for a locked joint; else the key without "$.".
  QString nameOf(const QString& key) const;
  /// The key of the first refused entry (in the form's order, then the tables' by key);
  /// empty when the study is valid. errors() holds its message.
  QString firstErrorKey() const;
  /// Shows the entry of `key` (scrolls to it, focuses and selects it).
  void focusEntry(const QString& key);
  /// The header above the fields (robot, study file, stance sole, mass, URDF).
  QLabel* modelLabel() const { return model_label_; }
  QTableWidget* jointTable() const { return joints_; }
  /// The locked joints (one row each, the posture editable: $.model.locked_joints.<joint>).
  QTableWidget* lockedTable() const { return locked_; }
  QCheckBox* imposedSpeedCheck() const { return imposed_check_; }
  QComboBox* algorithmCombo() const { return algorithm_; }

  // The joint table edits like a spreadsheet: select several cells (Shift, Ctrl, drag) and
  // type once to set them all; Delete puts the selected cells back to the URDF's values;
  // Ctrl+C / Ctrl+V copy and paste tab-separated blocks (one value pasted fills the
  // selection). Each of these, and the two below, is one undo step.

  /// A joint-table cell: row (chain order) and column (0 lower, 1 upper, 2 velocity, 3
  /// effort), with the text typed or pasted into it.
  struct CellText {
    int row = 0;
    int column = 0;
    QString text;
  };
  /// Sets the cells to their texts (in the shown units unless a text names its own, see
  /// parseLimit) as one edit. Returns the refusal in words (nothing changed), or empty.
  QString setCells(const QList<CellText>& cells);
  /// Puts the cells (row, column) back to the URDF's values: one edit; empty on success.
  QString resetCells(const QList<QPair<int, int>>& cells);
  /// Sets `column` of every leg joint to `text`: one edit; empty on success.
  QString setForAllJoints(int column, const QString& text);
  /// Gives the other leg the mirror image of one leg's limits (left → right when
  /// `left_to_right`), joints paired by name (l_/r_, left/right, L_/R_, _l/_r). Speeds and
  /// efforts are copied; a range is copied, or negated and swapped where the URDF's own
  /// ranges of the pair are each other's negation (a mirrored roll or yaw axis). A target
  /// field equal to its URDF value is no override. One edit; empty on success.
  QString mirrorLimits(bool left_to_right);
  /// The selected cells' texts as rows of tab-separated values (what Ctrl+C copies).
  QString selectionText() const;
  /// Pastes `text` (tab-separated rows) at the selection: one value fills every selected
  /// cell, a block starts at the top-left selected cell. Empty on success.
  QString pasteText(const QString& text);
  /// The units the joint table shows (and reads a value without a unit in). Remembered.
  LimitUnits limitUnits() const { return units_; }
  void setLimitUnits(LimitUnits units);
  /// Under the joint table: what the last bulk edit did, or why it was refused.
  QLabel* jointNote() const { return joint_note_; }

 Q_SIGNALS:
  void validityChanged(bool valid);
  /// Any refused entry appeared, changed its message or went away.
  void errorsChanged();

 private:
  struct Field {
    QLineEdit* edit = nullptr;
    QLabel* message = nullptr;
    QString label;  ///< the field's name as the form shows it ("Friction μ")
    bool integer = false;
    std::function<double(const Study&)> get;
    std::function<void(Study&, double)> set;
  };
  void addField(QFormLayout* form, const QString& key, const QString& label, const QString& unit,
                bool integer, std::function<double(const Study&)> get,
                std::function<void(Study&, double)> set, const QString& tooltip = {});
  void onFieldEdited(const QString& key);
  void onCellChanged(QTableWidgetItem* item);
  void onLockedChanged(QTableWidgetItem* item);
  void refreshLocked();
  void refresh();
  /// The header: robot, study file name, stance sole, mass, URDF path.
  void refreshModelLabel();
  void refreshJoints();
  void setError(const QString& key, const QString& message);
  /// The engine's (or the parser's) message about `key` in words: its name instead of its
  /// JSON path, a range as "must be ≥ 0 and ≤ 10", and what was typed ("you typed −0.7").
  QString inWords(const QString& key, const QString& message, const QString& typed) const;
  void resetJoint(int row);
  void retryRefused(const QString& changed);
  /// Applies per-cell changes (SI value, or nullopt for the URDF's) as one edit described
  /// by `description`; shows the outcome under the table. Empty on success.
  struct CellChange {
    int row = 0;
    int column = 0;
    std::optional<double> si;
  };
  QString applyCells(const std::vector<CellChange>& changes, const QString& description);
  void setJointNote(const QString& text, bool refused);
  /// The value a cell stands for (SI) and whether it is an override (else the URDF's).
  std::pair<double, bool> storedLimit(int row, int column) const;
  QList<QTableWidgetItem*> selectedLimitCells() const;
  void showJointMenu(const QPoint& at);
  /// Ctrl+C / Copy (nothing selected: the clipboard is left as it is); Delete / Reset.
  void copySelection() const;
  void resetSelection();
  /// Asks for one value of `column` for every leg joint (a dialog), then setForAllJoints.
  void askForAllJoints(int column, const QString& suggestion);
  bool eventFilter(QObject* watched, QEvent* event) override;
  void updateJointHeaders();
  void fitJointTable();

  StudyDocument* doc_;
  QHash<QString, Field> fields_;
  QStringList field_order_;  ///< keys in the form's order
  QHash<QString, QString> errors_;
  QCheckBox* imposed_check_ = nullptr;
  QComboBox* algorithm_ = nullptr;
  QTableWidget* joints_ = nullptr;
  QLabel* joint_message_ = nullptr;
  QLabel* joint_note_ = nullptr;
  QComboBox* angle_unit_ = nullptr;
  QComboBox* rate_unit_ = nullptr;
  LimitUnits units_;
  int bulk_serial_ = 0;  ///< each bulk edit its own undo step (no merging)
  QGroupBox* locked_box_ = nullptr;
  QTableWidget* locked_ = nullptr;
  QLabel* locked_message_ = nullptr;
  QLabel* model_label_ = nullptr;
  bool refreshing_ = false;
  bool retrying_ = false;
  QHash<QString, QTableWidgetItem*> refused_cells_;  // joint cells holding a refused value
};

}  // namespace gs::ui
