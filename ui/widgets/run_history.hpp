#pragma once
// The Runs dock: every solve of this session kept with the study edits that produced it
// (what changed since the run before, in the editor's words: "Friction μ 0.7 → 0.5"), one
// row each, newest last. Double-click or Show shows a run again; Pin makes it the reference
// the result views overlay and compare against (ResultViews::setReference).

#include <QDateTime>
#include <QWidget>

#include <functional>
#include <vector>

#include "ui/widgets/engine_runner.hpp"

class QPushButton;
class QTableWidget;

namespace gs::ui {

struct RunRecord {
  int number = 0;  ///< 1, 2, … in the order the runs ended
  QDateTime finished;
  SolveOutcome outcome;
  /// What changed in the study since the previous run, in words ("first run", "no change",
  /// "Friction μ 0.7 → 0.5; r_knee velocity limit 5.24 → 4").
  QString changes;
};

class RunHistory : public QWidget {
  Q_OBJECT
 public:
  /// `name_of` turns a study key ("$.contact.friction_coefficient") into the editor's words.
  explicit RunHistory(std::function<QString(const QString&)> name_of, QWidget* parent = nullptr);

  /// Keeps a finished solve (one with a result); returns its record.
  const RunRecord& add(const SolveOutcome& outcome);
  const std::vector<RunRecord>& records() const { return records_; }
  /// The most runs kept; past it the oldest run that is not the reference is dropped.
  static constexpr std::size_t kMaxRecords = 100;
  /// Index into records() of the pinned reference; -1 if none.
  int referenceIndex() const { return reference_; }
  /// Pins record `index` as the reference (emits referenceChanged); -1 unpins, and so does a
  /// run without a gait (one that evaluated nothing).
  void setReference(int index);
  /// The selected row's index (-1: none).
  int selectedIndex() const;
  QTableWidget* table() const { return table_; }

  /// The differences between two studies' JSON (studyToJson), each "Name old → new", in the
  /// order of the keys; `limit` items at most, then "and N more".
  static QString differences(const std::string& before_json, const std::string& after_json,
                             const std::function<QString(const QString&)>& name_of, int limit = 4);

 Q_SIGNALS:
  void showRequested(int index);
  void referenceChanged(int index);

 private:
  void addRow(const RunRecord& r);
  void markReference();

  std::function<QString(const QString&)> name_of_;
  std::vector<RunRecord> records_;
  int reference_ = -1;
  QTableWidget* table_;
  QPushButton *show_, *pin_, *unpin_;
};

}  // namespace gs::ui
