// The study editor's joint table as a spreadsheet, through its real widgets on the offscreen
// platform: units shown and typed (rad, deg, rad/s, rpm, deg/s, N·m), one value typed into a
// multi-cell selection, "set for all joints", mirror left ↔ right (copied, or negated and
// swapped where the URDF's ranges mirror), Delete, copy and paste, each one undo step named
// in words; the table as tall as its rows inside the dock (no scrolling inside a scrolling
// dock), every column reachable at the dock's default width.

#include <QtTest>

#include <QAbstractButton>
#include <QApplication>
#include <QClipboard>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QScrollArea>
#include <QScrollBar>
#include <QTableWidget>
#include <QUndoStack>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "io/study.hpp"
#include "ui/core/units.hpp"
#include "ui/widgets/main_window.hpp"
#include "ui/widgets/study_document.hpp"
#include "ui/widgets/study_editor.hpp"
#include "widget_support.hpp"

using namespace gs;
using namespace gs::ui;
using namespace gs::ui::test;

namespace {

constexpr int kLower = 0, kUpper = 1, kVelocity = 2, kEffort = 3;

const JointLimitOverride* overrideOf(const StudyDocument& doc, const std::string& joint) {
  const auto it = doc.study().joints.find(joint);
  return it == doc.study().joints.end() ? nullptr : &it->second;
}

int rowOf(const StudyDocument& doc, const std::string& joint) {
  const auto& joints = doc.prepared().chain().joints();
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == joint) return static_cast<int>(i);
  }
  return -1;
}

void select(QTableWidget* t, int top, int left, int bottom, int right) {
  t->clearSelection();
  t->setCurrentCell(top, left, QItemSelectionModel::NoUpdate);
  t->setRangeSelected(QTableWidgetSelectionRange(top, left, bottom, right), true);
}

}  // namespace

class TestStudyEditor : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;

  QString paperStudy() { return writeStudy(tmp_.filePath("paper.json"), paperStudyJson()); }

 private Q_SLOTS:
  void initTestCase() {
    QVERIFY(tmp_.isValid());
    isolateSettings(tmp_);
  }
  void init() { QSettings().clear(); }

  void limitsAreReadInTheUnitTheyName() {
    const LimitUnits si;
    LimitUnits shown;
    shown.angle = AngleUnit::Degree;
    shown.rate = RateUnit::Rpm;
    double v = 0;
    QString why;
    QVERIFY(parseLimit("4", LimitQuantity::Rate, si, v, why));
    QCOMPARE(v, 4.0);
    QVERIFY(parseLimit("30 rpm", LimitQuantity::Rate, si, v, why));
    QCOMPARE(v, std::numbers::pi);
    QVERIFY(parseLimit("30", LimitQuantity::Rate, shown, v, why));  // the shown unit
    QCOMPARE(v, std::numbers::pi);
    QVERIFY(parseLimit("2 rad/s", LimitQuantity::Rate, shown, v, why));  // its own unit
    QCOMPARE(v, 2.0);
    QVERIFY(parseLimit("180 deg/s", LimitQuantity::Rate, si, v, why));
    QCOMPARE(v, std::numbers::pi);
    QVERIFY(parseLimit("−90°", LimitQuantity::Angle, si, v, why));  // a minus sign, a degree
    QCOMPARE(v, -std::numbers::pi / 2);
    QVERIFY(parseLimit("45", LimitQuantity::Angle, shown, v, why));
    QCOMPARE(v, std::numbers::pi / 4);
    QVERIFY(parseLimit("1,5 N·m", LimitQuantity::Torque, si, v, why));  // a decimal comma
    QCOMPARE(v, 1.5);
    QVERIFY(parseLimit("1.5 Nm", LimitQuantity::Torque, si, v, why));
    QVERIFY(parseLimit("1e-1 N m", LimitQuantity::Torque, si, v, why));
    QCOMPARE(v, 0.1);
    QVERIFY(!parseLimit("90 deg", LimitQuantity::Rate, si, v, why));
    QVERIFY2(why.contains("deg is not a unit of a joint speed"), qPrintable(why));
    QVERIFY(!parseLimit("fast", LimitQuantity::Rate, si, v, why));
    QCOMPARE(why, QString("'fast' is not a number"));
    QVERIFY(!parseLimit("3 furlongs", LimitQuantity::Angle, si, v, why));
    QVERIFY2(why.contains("'furlongs' is not a unit GaitStudio knows"), qPrintable(why));
    QVERIFY(!parseLimit("1,000", LimitQuantity::Torque, si, v, why));  // 1 or 1000?
    QVERIFY2(why.contains("ambiguous"), qPrintable(why));
    QVERIFY(parseLimit("1,25", LimitQuantity::Torque, si, v, why));
    QCOMPARE(v, 1.25);
    QVERIFY(parseLimit(".5", LimitQuantity::Torque, si, v, why) && v == 0.5);
    QVERIFY(parseLimit("5.", LimitQuantity::Torque, si, v, why) && v == 5.0);
    QVERIFY(parseLimit("+3 rpm", LimitQuantity::Rate, si, v, why) && v == std::numbers::pi / 10);
    QVERIFY(!parseLimit("-", LimitQuantity::Angle, si, v, why));
    QVERIFY(namesUnit("30 rpm") && namesUnit("90°") && namesUnit("1.5N·m"));
    QVERIFY(!namesUnit("30") && !namesUnit("-1e-3") && !namesUnit(" 2.5 "));
    QVERIFY(!parseLimit("", LimitQuantity::Angle, si, v, why));
    QVERIFY(!parseLimit("1e999", LimitQuantity::Angle, si, v, why));
    QVERIFY2(why.contains("not a finite number"), qPrintable(why));
    QCOMPARE(formatLimit(4.0, LimitQuantity::Rate, shown), QString("38.1972"));
    QCOMPARE(formatLimit(0.1, LimitQuantity::Rate, si), QString("0.1"));
    QCOMPARE(unitSymbol(LimitQuantity::Torque, si), QString("N·m"));
  }

  void theSolverIsChosenInOneUndoStep() {
    StudyDocument doc;
    doc.load(paperStudy());
    StudyEditor ed(&doc);
    QComboBox* a = ed.algorithmCombo();
    QVERIFY(a);
    QCOMPARE(a->objectName(), QString("$.solver.algorithm"));
    QCOMPARE(a->currentData().toString(), QString("sqp"));
    QCOMPARE(doc.study().solver.algorithm, SolverAlgorithm::Sqp);
    ed.show();
    QVERIFY(QTest::qWaitForWindowExposed(&ed));
    a->setFocus();
    QTest::keyClick(a, Qt::Key_Down);  // as a user picks the next entry
    QCOMPARE(doc.study().solver.algorithm, SolverAlgorithm::Slsqp);
    QCOMPARE(doc.undoStack()->count(), 1);
    QCOMPARE(doc.undoStack()->undoText(), QString("Set the solver to SLSQP (NLopt)"));
    doc.undoStack()->undo();
    QCOMPARE(doc.study().solver.algorithm, SolverAlgorithm::Sqp);
    QCOMPARE(a->currentIndex(), 0);  // the editor follows the undo
  }

  void oneValueTypedIntoASelectionSetsEveryCellInOneUndoStep() {
    StudyDocument doc;
    doc.load(paperStudy());
    StudyEditor ed(&doc);
    ed.show();
    QVERIFY(QTest::qWaitForWindowExposed(&ed));
    QTableWidget* t = ed.jointTable();
    select(t, 0, kVelocity, 11, kVelocity);
    QCOMPARE(t->selectedItems().size(), 12);
    // Typed as a user types: the key opens the current cell's editor, Return commits it.
    t->setFocus();
    QTest::keyClick(t, Qt::Key_4);
    auto* editor = t->viewport()->findChild<QLineEdit*>();
    QVERIFY(editor);
    QTest::keyClick(editor, Qt::Key_Return);
    QTRY_COMPARE(doc.undoStack()->count(), 1);  // the delegate commits from the event loop
    for (const auto& j : doc.prepared().chain().joints()) {
      const JointLimitOverride* o = overrideOf(doc, j.name);
      QVERIFY2(o && o->velocity_radps && *o->velocity_radps == 4.0, j.name.c_str());
      QVERIFY(!o->effort_Nm);
    }
    QCOMPARE(doc.undoStack()->count(), 1);
    QCOMPARE(doc.undoStack()->undoText(),
             QString("Set the velocity limit of all 12 joints to 4 rad/s"));
    QVERIFY(ed.jointNote()->isVisibleTo(&ed));
    QVERIFY(ed.jointNote()->text().startsWith("Set the velocity limit of all 12 joints"));
    for (int r = 0; r < 12; ++r) {
      QCOMPARE(t->item(r, kVelocity)->text(), QString("4"));
      QVERIFY(t->item(r, kVelocity)->font().bold());
    }
    doc.undoStack()->undo();
    QVERIFY(doc.study().joints.empty());
    QCOMPARE(t->item(5, kVelocity)->text(), QString("5.24"));

    // A selection over two columns and two joints; one refusal refuses them all.
    select(t, 2, kVelocity, 3, kEffort);
    t->item(2, kVelocity)->setText("3");
    QCOMPARE(doc.undoStack()->index(), 1);
    const std::string j2 = doc.prepared().chain().joints()[2].name;
    const std::string j3 = doc.prepared().chain().joints()[3].name;
    QCOMPARE(*overrideOf(doc, j3)->effort_Nm, 3.0);
    QCOMPARE(doc.undoStack()->undoText(),
             QString("Set 4 joint limits of %1, %2").arg(j2.c_str(), j3.c_str()));
    select(t, 2, kVelocity, 3, kEffort);
    t->item(3, kEffort)->setText("-2");  // a negative limit: refused for all four
    QCOMPARE(doc.undoStack()->index(), 1);
    QCOMPARE(*overrideOf(doc, j3)->effort_Nm, 3.0);
    QCOMPARE(t->item(3, kEffort)->text(), QString("3"));  // the study's value is back
    QVERIFY2(ed.jointNote()->text().contains("refused, nothing changed"),
             qPrintable(ed.jointNote()->text()));
    QVERIFY(ed.isValid());  // a refused bulk edit leaves no refused cell behind
    // Typed into one cell (nothing else selected): that cell alone, as before.
    t->clearSelection();
    t->item(0, kUpper)->setText("0.4");
    QCOMPARE(doc.undoStack()->undoText(),
             QString("Edit %1 upper limit").arg(doc.prepared().chain().joints()[0].name.c_str()));
  }

  void setForAllJointsAndUnitsAPersonReads() {
    StudyDocument doc;
    doc.load(paperStudy());
    auto ed = std::make_unique<StudyEditor>(&doc);
    QTableWidget* t = ed->jointTable();
    QCOMPARE(ed->setForAllJoints(kEffort, "1.5 N·m"), QString());
    for (const auto& j : doc.prepared().chain().joints())
      QCOMPARE(*overrideOf(doc, j.name)->effort_Nm, 1.5);
    QCOMPARE(doc.undoStack()->undoText(),
             QString("Set the effort limit of all 12 joints to 1.5 N·m"));
    // Refused: nothing changes, the note says why in words, and no undo step is added.
    const QString why = ed->setForAllJoints(kVelocity, "-1");
    QVERIFY2(why.contains("velocity limit must be > 0") && why.contains("you typed"),
             qPrintable(why));
    QCOMPARE(doc.undoStack()->count(), 1);
    QVERIFY(!overrideOf(doc, doc.prepared().chain().joints()[0].name)->velocity_radps);
    QVERIFY(ed->jointNote()->styleSheet().contains("#b00020"));
    QVERIFY(ed->setForAllJoints(kVelocity, "90 deg").contains("not a unit of a joint speed"));

    // rpm and degrees: the headers, the cells and what is typed.
    LimitUnits u;
    u.angle = AngleUnit::Degree;
    u.rate = RateUnit::Rpm;
    ed->setLimitUnits(u);
    QCOMPARE(t->horizontalHeaderItem(kVelocity)->text(), QString("velocity\n(rpm)"));
    QCOMPARE(t->horizontalHeaderItem(kLower)->text(), QString("lower\n(deg)"));
    QCOMPARE(t->horizontalHeaderItem(kEffort)->text(), QString("effort\n(N·m)"));
    QCOMPARE(t->item(0, kVelocity)->text(), QString("50.0383"));  // 5.24 rad/s
    const int knee = rowOf(doc, "r_knee");
    QVERIFY(knee >= 0);
    QCOMPARE(t->item(knee, kUpper)->text(), QString("119.977"));  // 2.094 rad
    t->item(knee, kVelocity)->setText("30");
    QCOMPARE(*overrideOf(doc, "r_knee")->velocity_radps, std::numbers::pi);
    QCOMPARE(t->item(knee, kVelocity)->text(), QString("30"));
    t->item(knee, kVelocity)->setText("2 rad/s");
    QCOMPARE(*overrideOf(doc, "r_knee")->velocity_radps, 2.0);
    t->item(knee, kVelocity)->setText("12 deg");
    QVERIFY(!ed->isValid());
    QVERIFY2(ed->errors()
                 .value("$.joints.r_knee.velocity_radps")
                 .contains("not a unit of a joint speed"),
             qPrintable(ed->errors().value("$.joints.r_knee.velocity_radps")));
    QCOMPARE(*overrideOf(doc, "r_knee")->velocity_radps, 2.0);
    // The units are remembered.
    ed = std::make_unique<StudyEditor>(&doc);
    QCOMPARE(ed->jointTable()->horizontalHeaderItem(kVelocity)->text(), QString("velocity\n(rpm)"));
    QCOMPARE(ed->findChild<QComboBox*>("rateUnit")->currentText(), QString("rpm"));
  }

  void deleteCopyAndPaste() {
    StudyDocument doc;
    doc.load(paperStudy());
    StudyEditor ed(&doc);
    ed.show();
    QVERIFY(QTest::qWaitForWindowExposed(&ed));
    QTableWidget* t = ed.jointTable();
    QCOMPARE(ed.setForAllJoints(kVelocity, "4"), QString());
    QCOMPARE(ed.setForAllJoints(kEffort, "2"), QString());
    // Copy a 2 × 2 block, paste it two rows lower: one undo step.
    t->item(0, kEffort)->setText("1.25");
    select(t, 0, kVelocity, 1, kEffort);
    t->setFocus();
    QTest::keySequence(t, QKeySequence::Copy);
    QCOMPARE(QApplication::clipboard()->text(), QString("4\t1.25\n4\t2"));
    QCOMPARE(ed.selectionText(), QString("4\t1.25\n4\t2"));
    select(t, 4, kVelocity, 4, kVelocity);
    const int steps = doc.undoStack()->index();
    QTest::keySequence(t, QKeySequence::Paste);
    QCOMPARE(doc.undoStack()->index(), steps + 1);
    const auto& chain = doc.prepared().chain().joints();
    QCOMPARE(*overrideOf(doc, chain[4].name)->effort_Nm, 1.25);
    QCOMPARE(*overrideOf(doc, chain[5].name)->effort_Nm, 2.0);
    // One value pasted fills the selection.
    select(t, 6, kVelocity, 11, kVelocity);
    QCOMPARE(ed.pasteText("3.5\n"), QString());
    for (int r = 6; r < 12; ++r) QCOMPARE(*overrideOf(doc, chain[r].name)->velocity_radps, 3.5);
    // A block that does not fit is refused, naming where.
    select(t, 11, kEffort, 11, kEffort);
    QVERIFY(ed.pasteText("1\t2\n3\t4").contains("does not fit"));
    // Delete: the selection back to the URDF, one undo step; a joint with nothing left
    // overridden has no override at all.
    QCOMPARE(ed.setForAllJoints(kEffort, "2"), QString());
    select(t, 0, kVelocity, 11, kEffort);
    QTest::keyClick(t, Qt::Key_Delete);
    QVERIFY(doc.study().joints.empty());
    QCOMPARE(doc.undoStack()->undoText(), QString("Reset 24 limits of 12 joints to the URDF's"));
    QVERIFY(!t->item(0, kVelocity)->font().bold());
    doc.undoStack()->undo();
    QCOMPARE(doc.study().joints.size(), 12u);
  }

  void mirrorCopiesOrNegatesAsTheUrdfsRangesDo() {
    // A robot whose hip roll ranges mirror by negation (right [−0.3, 0.5], left [−0.5, 0.3]);
    // every other pair has equal ranges. The meshes are SPEJBL's, by absolute path.
    std::ifstream in(GAITSTUDIO_SPEJBL_URDF);
    std::stringstream ss;
    ss << in.rdbuf();
    std::string urdf = ss.str();
    const std::string meshes = std::string(GAITSTUDIO_MODELS_DIR) + "/spejbl/meshes/";
    for (std::size_t at = 0; (at = urdf.find("filename=\"meshes/", at)) != std::string::npos;)
      urdf.replace(at, 17, "filename=\"" + meshes), at += meshes.size();
    auto setRange = [&](const std::string& joint, const char* lower, const char* upper) {
      const std::size_t j = urdf.find("<joint name=\"" + joint + "\"");
      QVERIFY(j != std::string::npos);
      const std::size_t l = urdf.find("<limit ", j);
      const std::size_t e = urdf.find("/>", l);
      urdf.replace(l, e - l,
                   std::string("<limit lower=\"") + lower + "\" upper=\"" + upper +
                       "\" velocity=\"5.24\" effort=\"2.5\"");
    };
    setRange("r_hip_roll", "-0.3", "0.5");
    setRange("l_hip_roll", "-0.5", "0.3");
    writeText(tmp_.filePath("mirrored.urdf"), urdf);
    json j = paperStudyJson();
    j["model"]["urdf"] = tmp_.filePath("mirrored.urdf").toStdString();
    StudyDocument doc;
    doc.load(writeStudy(tmp_.filePath("mirrored.json"), j));
    StudyEditor ed(&doc);
    QTableWidget* t = ed.jointTable();
    const int r_roll = rowOf(doc, "r_hip_roll"), r_knee = rowOf(doc, "r_knee");
    t->item(r_roll, kLower)->setText("-0.2");
    t->item(r_roll, kVelocity)->setText("3");
    t->item(r_knee, kUpper)->setText("1.5");
    t->item(r_knee, kEffort)->setText("2");
    // Something on the left leg that the mirror overwrites: the left knee's velocity.
    t->item(rowOf(doc, "l_knee"), kVelocity)->setText("1");
    const int before = doc.undoStack()->index();
    QCOMPARE(ed.mirrorLimits(false), QString());
    QCOMPARE(doc.undoStack()->index(), before + 1);
    QCOMPARE(doc.undoStack()->undoText(),
             QString("Mirror the right leg's limits onto the left leg"));
    const JointLimitOverride* roll = overrideOf(doc, "l_hip_roll");
    QVERIFY(roll);
    QVERIFY(!roll->lower_rad);        // −0.5 is the URDF's own: no override
    QCOMPARE(*roll->upper_rad, 0.2);  // −(−0.2): the axis mirrors
    QCOMPARE(*roll->velocity_radps, 3.0);
    const JointLimitOverride* knee = overrideOf(doc, "l_knee");
    QVERIFY(knee);
    QCOMPARE(*knee->upper_rad, 1.5);  // equal ranges: copied
    QCOMPARE(*knee->effort_Nm, 2.0);
    QVERIFY(!knee->velocity_radps);  // the right knee's own (URDF) velocity
    QVERIFY(!overrideOf(doc, "l_ankle_pitch"));
    // And back: left → right gives the right leg what it had.
    const Study right = doc.study();
    QCOMPARE(ed.mirrorLimits(true), QString());
    QCOMPARE(studyToJson(doc.study()), studyToJson(right));
  }

  void mirrorNegatesRollAndYawRangesOfSpejbl() {
    // SPEJBL's ranges are symmetric (±0.524 rad for both hip rolls), so only the axes say
    // that a roll range mirrors negated: left hip roll [−0.1, 0.524] is right [−0.524, 0.1].
    StudyDocument doc;
    doc.load(paperStudy());
    StudyEditor ed(&doc);
    QTableWidget* t = ed.jointTable();
    t->item(rowOf(doc, "l_hip_roll"), kLower)->setText("-0.1");
    t->item(rowOf(doc, "l_hip_pitch"), kLower)->setText("-0.5");
    QCOMPARE(ed.mirrorLimits(true), QString());
    const JointLimitOverride* roll = overrideOf(doc, "r_hip_roll");
    QVERIFY(roll);
    QVERIFY(!roll->lower_rad);  // −0.524: the URDF's
    QCOMPARE(*roll->upper_rad, 0.1);
    const JointLimitOverride* pitch = overrideOf(doc, "r_hip_pitch");
    QVERIFY(pitch);
    QCOMPARE(*pitch->lower_rad, -0.5);  // a pitch axis: copied
    QVERIFY(!pitch->upper_rad);
    // Again: nothing to change, no undo step, and the note says so.
    const int steps = doc.undoStack()->index();
    QCOMPARE(ed.mirrorLimits(true), QString());
    QCOMPARE(doc.undoStack()->index(), steps);
    QVERIFY2(ed.jointNote()->text().startsWith("Nothing to change"),
             qPrintable(ed.jointNote()->text()));
  }

  void aRefusedCellKeepsItsUnitAndIsRetriedAfterABulkEdit() {
    StudyDocument doc;
    doc.load(paperStudy());
    StudyEditor ed(&doc);
    QTableWidget* t = ed.jointTable();
    const int knee = rowOf(doc, "r_knee");
    t->item(knee, kLower)->setText("2.5");  // above the URDF's upper 2.094 rad: refused
    QVERIFY(!ed.isValid());
    LimitUnits deg;
    deg.angle = AngleUnit::Degree;
    ed.setLimitUnits(deg);
    QCOMPARE(t->item(knee, kLower)->text(), QString("2.5 rad"));  // not 2.5°
    // Raising every upper limit to 3 rad lets the refused lower in, as typed: 2.5 rad.
    QCOMPARE(ed.setForAllJoints(kUpper, "3 rad"), QString());
    QVERIFY(ed.isValid());
    QCOMPARE(*overrideOf(doc, "r_knee")->lower_rad, 2.5);
    QCOMPARE(*overrideOf(doc, "r_knee")->upper_rad, 3.0);
    // Copied and pasted back in degrees, the cells keep their values exactly (6 digits shown).
    doc.undoStack()->undo();
    doc.undoStack()->undo();
    QVERIFY(doc.study().joints.empty());
    select(t, 0, kLower, 11, kUpper);
    const QString shown = ed.selectionText();
    QVERIFY2(shown.contains("-44.9772"), qPrintable(shown));  // −0.785 rad
    const int steps = doc.undoStack()->index();
    QCOMPARE(ed.pasteText(shown), QString());
    QCOMPARE(doc.undoStack()->index(), steps);
    QVERIFY(doc.study().joints.empty());
    // One joint's range pasted onto another that shows other values: converted, 6 digits.
    select(t, 0, kLower, 0, kUpper);
    const QString first = ed.selectionText();
    select(t, knee, kLower, knee, kLower);
    QCOMPARE(ed.pasteText(first), QString());
    const double lower = *overrideOf(doc, "r_knee")->lower_rad;
    QVERIFY(std::abs(lower - doc.prepared().chain().joints()[0].limits.lower_rad) < 1e-6);
  }

  void theTableIsAsTallAsItsRowsAndFitsTheDock() {
    MainWindow w(fresh());
    w.resize(1366, 768);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QTableWidget* t = w.editor()->jointTable();
    QTRY_VERIFY(t->isVisible());
    // No scroll bar of its own: every row is inside the table's height.
    QCOMPARE(t->verticalScrollBar()->maximum(), 0);
    QVERIFY(t->rowViewportPosition(11) + t->rowHeight(11) <= t->viewport()->height());
    QCOMPARE(t->horizontalScrollBar()->maximum(), 0);
    // At the dock's default width every column, the reset buttons included, is on screen
    // without scrolling the dock sideways.
    auto* dock = w.findChild<QDockWidget*>("StudyDock");
    QVERIFY(dock);
    auto* area = w.editor()->findChild<QScrollArea*>();
    QVERIFY(area);
    QVERIFY2(area->horizontalScrollBar()->maximum() == 0,
             qPrintable(QString("the editor is %1 px wide in a %2 px dock")
                            .arg(w.editor()->minimumSizeHint().width())
                            .arg(dock->width())));
    QWidget* reset = t->cellWidget(0, 4);
    QVERIFY(reset && reset->isVisible());
    const QPoint right = reset->mapTo(area->viewport(), QPoint(reset->width() - 1, 0));
    QVERIFY2(right.x() < area->viewport()->width(), qPrintable(QString::number(right.x())));
    // The table as the dock shows it, for docs/app.md (written into the test output folder).
    QCOMPARE(w.editor()->setForAllJoints(kVelocity, "4"), QString());
    area->ensureWidgetVisible(t->parentWidget(), 0, 0);  // the group: its tools, then the table
    QTest::qWait(20);
    const QString file = QDir(GAITSTUDIO_TEST_OUTPUT_DIR).filePath("study-editor-joint-table.png");
    QDir().mkpath(GAITSTUDIO_TEST_OUTPUT_DIR);
    QVERIFY2(dock->grab().save(file), qPrintable(file));
  }
};

QTEST_MAIN(TestStudyEditor)
#include "test_study_editor.moc"
