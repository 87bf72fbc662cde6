#include "ui/widgets/study_editor.hpp"

#include <QAbstractButton>
#include <QApplication>
#include <QCheckBox>
#include <QClipboard>
#include <QComboBox>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QInputDialog>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QLocale>
#include <QMenu>
#include <QRegularExpression>
#include <QScrollArea>
#include <QSet>
#include <QSettings>
#include <QStyledItemDelegate>
#include <QTableWidget>
#include <QToolButton>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>

#include "model/biped.hpp"
#include "model/symmetry.hpp"
#include "ui/widgets/study_document.hpp"

namespace gs::ui {
namespace {

QString formatNumber(double v, bool integer) {
  return integer ? QString::number(static_cast<long long>(std::llround(v)))
                 : QLocale::c().toString(v, 'g', 12);
}

/// Parses a field's text: C locale ("0.58", "1e-6"), finite; integers for integer fields.
bool parseNumber(const QString& text, bool integer, double& out, QString& why) {
  const QString t = text.trimmed();
  if (t.isEmpty()) {
    why = QObject::tr("a value is required");
    return false;
  }
  bool ok = false;
  if (integer) {
    const qlonglong v = QLocale::c().toLongLong(t, &ok);
    if (!ok) {
      why = QObject::tr("'%1' is not a whole number").arg(t);
      return false;
    }
    // Every integer setting is an int: a larger number would not survive the cast.
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
      why = QObject::tr("'%1' is out of range").arg(t);
      return false;
    }
    out = static_cast<double>(v);
    return true;
  }
  const double v = QLocale::c().toDouble(t, &ok);
  if (!ok || !std::isfinite(v)) {
    why = QObject::tr("'%1' is not a finite number").arg(t);
    return false;
  }
  out = v;
  return true;
}

enum JointColumn { kLower, kUpper, kVelocity, kEffort, kReset, kColumns };
enum LockedColumn { kPosture, kMerged, kFrom, kLockedColumns };
const char* kJointKeys[4] = {"lower_rad", "upper_rad", "velocity_radps", "effort_Nm"};

std::optional<double>& overrideField(JointLimitOverride& o, int column) {
  switch (column) {
    case kLower: return o.lower_rad;
    case kUpper: return o.upper_rad;
    case kVelocity: return o.velocity_radps;
    default: return o.effort_Nm;
  }
}

double urdfLimit(const JointLimits& l, int column) {
  switch (column) {
    case kLower: return l.lower_rad;
    case kUpper: return l.upper_rad;
    case kVelocity: return l.velocity_radps;
    default: return l.effort_Nm;
  }
}

/// The other side's joint by the usual name patterns (l_/r_, L_/R_, left/right, Left/Right,
/// _l/_r, _L/_R, tried at every place they occur), among `names`; empty if none. `is_left`
/// says whether `name` is the left one.
std::string mirrorJoint(const std::string& name, const std::vector<std::string>& names,
                        bool* is_left = nullptr) {
  static const std::pair<const char*, const char*> kPairs[] = {
      {"l_", "r_"}, {"L_", "R_"}, {"left", "right"}, {"Left", "Right"}, {"_l", "_r"}, {"_L", "_R"}};
  for (const auto& [a, b] : kPairs) {
    for (const auto& [from, to] : {std::pair{a, b}, std::pair{b, a}}) {
      const std::string_view f(from);
      for (std::size_t at = name.find(f); at != std::string::npos; at = name.find(f, at + 1)) {
        std::string other = name;
        other.replace(at, f.size(), to);
        if (other != name && std::find(names.begin(), names.end(), other) != names.end()) {
          if (is_left) *is_left = from == a;
          return other;
        }
      }
    }
  }
  return {};
}

LimitQuantity quantityOf(int column) {
  return column == kVelocity ? LimitQuantity::Rate
         : column == kEffort ? LimitQuantity::Torque
                             : LimitQuantity::Angle;
}

QString columnName(int column) {
  switch (column) {
    case kLower: return QObject::tr("lower limit");
    case kUpper: return QObject::tr("upper limit");
    case kVelocity: return QObject::tr("velocity limit");
    default: return QObject::tr("effort limit");
  }
}

/// A menu entry that calls `f` (in `context`'s thread and lifetime).
template <class F>
QAction* addEntry(QMenu* menu, const QString& text, QObject* context, F f) {
  QAction* a = menu->addAction(text);
  QObject::connect(a, &QAction::triggered, context, std::move(f));
  return a;
}

/// The joint table shows each limit to 6 significant digits; the cell holds (and its editor
/// and Ctrl+C give) the value to 12 digits in rad, rad/s and N m, to 6 in a converted unit
/// (setCells reads a cell's own text back as the value it stands for).
class LimitDelegate : public QStyledItemDelegate {
 public:
  using QStyledItemDelegate::QStyledItemDelegate;
  QString displayText(const QVariant& value, const QLocale& locale) const override {
    bool ok = false;
    const double v = QLocale::c().toDouble(value.toString(), &ok);
    return ok ? QLocale::c().toString(v, 'g', 6) : QStyledItemDelegate::displayText(value, locale);
  }
};

}  // namespace

StudyEditor::StudyEditor(StudyDocument* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
  auto* outer = new QVBoxLayout(this);
  outer->setContentsMargins(0, 0, 0, 0);
  auto* scroll = new QScrollArea(this);
  scroll->setWidgetResizable(true);
  outer->addWidget(scroll);
  auto* body = new QWidget(scroll);
  scroll->setWidget(body);
  auto* layout = new QVBoxLayout(body);

  model_label_ = new QLabel(body);
  model_label_->setWordWrap(true);
  model_label_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(model_label_);

  auto group = [&](const QString& title) {
    auto* box = new QGroupBox(title, body);
    auto* form = new QFormLayout(box);
    form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
    layout->addWidget(box);
    return form;
  };

  QFormLayout* timing = group(tr("Timing"));
  addField(
      timing, "$.timing.step_duration_s", tr("T_s"), tr("s"), false,
      [](const Study& s) { return s.problem.timing.step_duration_s; },
      [](Study& s, double v) { s.problem.timing.step_duration_s = v; },
      tr("Duration of the single support (the half step)"));
  addField(
      timing, "$.timing.segments", tr("Spline segments n"), {}, true,
      [](const Study& s) { return s.problem.timing.segments; },
      [](Study& s, double v) {
        s.problem.timing.segments = static_cast<int>(v);
        s.initial_guess.reset();  // its size depends on n
      },
      tr("n − 1 intermediate configurations; the parameter vector has 12 (n − 1) + 19 entries"));
  addField(
      timing, "$.timing.samples", tr("Samples"), {}, true,
      [](const Study& s) { return s.problem.timing.samples; },
      [](Study& s, double v) { s.problem.timing.samples = static_cast<int>(v); },
      tr("Sample times for the cost integral and the constraints, both ends included"));

  QFormLayout* speed = group(tr("Speed"));
  imposed_check_ = new QCheckBox(tr("Impose the speed d / T_s"), body);
  speed->addRow(imposed_check_);
  addField(
      speed, "$.speed.imposed_mps", tr("Imposed speed"), tr("m/s"), false,
      [](const Study& s) {
        return s.problem.imposed_speed_mps > 0 ? s.problem.imposed_speed_mps : 0.3;
      },
      [](Study& s, double v) { s.problem.imposed_speed_mps = v; },
      tr("The Fig. 8 problem: the half step length is d = v T_s"));
  connect(imposed_check_, &QCheckBox::toggled, this, [this](bool on) {
    if (refreshing_) return;
    Field& f = fields_["$.speed.imposed_mps"];
    f.edit->setEnabled(on);
    if (!on) {
      setError("$.speed.imposed_mps", {});
      doc_->edit("$.speed", tr("Free speed"), [](Study& s) { s.problem.imposed_speed_mps = 0.0; });
    } else {
      onFieldEdited("$.speed.imposed_mps");
    }
  });

  QFormLayout* contact = group(tr("Contact"));
  addField(
      contact, "$.contact.friction_coefficient", tr("Friction μ"), {}, false,
      [](const Study& s) { return s.problem.contact.friction_coefficient; },
      [](Study& s, double v) { s.problem.contact.friction_coefficient = v; });
  addField(
      contact, "$.contact.sole_length_m", tr("Sole length"), tr("m"), false,
      [](const Study& s) { return s.problem.contact.sole_length_m; },
      [](Study& s, double v) { s.problem.contact.sole_length_m = v; },
      tr("The CoP must stay within −L ≤ x ≤ 0 in the sole frame"));
  addField(
      contact, "$.contact.sole_width_m", tr("Sole width"), tr("m"), false,
      [](const Study& s) { return s.problem.contact.sole_width_m; },
      [](Study& s, double v) { s.problem.contact.sole_width_m = v; },
      tr("The CoP must stay within |y| ≤ w/2 in the sole frame"));

  QFormLayout* geometry = group(tr("Geometric limits"));
  addField(
      geometry, "$.geometry.max_hip_ankle_distance_m", tr("Max hip–ankle distance"), tr("m"), false,
      [](const Study& s) { return s.problem.geometry.max_hip_ankle_distance_m; },
      [](Study& s, double v) { s.problem.geometry.max_hip_ankle_distance_m = v; });
  addField(
      geometry, "$.geometry.min_lateral_gap_m", tr("Min lateral gap"), tr("m"), false,
      [](const Study& s) { return s.problem.geometry.min_lateral_gap_m; },
      [](Study& s, double v) { s.problem.geometry.min_lateral_gap_m = v; });
  addField(
      geometry, "$.geometry.swing_clearance_m", tr("Swing clearance"), tr("m"), false,
      [](const Study& s) { return s.problem.geometry.swing_clearance_m; },
      [](Study& s, double v) { s.problem.geometry.swing_clearance_m = v; });
  addField(
      geometry, "$.geometry.min_normal_force_N", tr("Min normal force"), tr("N"), false,
      [](const Study& s) { return s.problem.geometry.min_normal_force_N; },
      [](Study& s, double v) { s.problem.geometry.min_normal_force_N = v; });

  QFormLayout* solver = group(tr("Solver"));
  algorithm_ = new QComboBox(this);
  algorithm_->setObjectName("$.solver.algorithm");
  algorithm_->addItem(tr("SQP (GaitStudio's own)"), QStringLiteral("sqp"));
  algorithm_->addItem(tr("SLSQP (NLopt)"), QStringLiteral("slsqp"));
  algorithm_->setToolTip(
      tr("The same method (SQP, as the paper's fmincon) on the same rows.\nSQP: GaitStudio's "
         "own, whose subproblem works on the rows near activity; the paper solve about 15x "
         "faster.\nSLSQP: NLopt's, the former default.\n$.solver.algorithm"));
  solver->addRow(tr("Algorithm"), algorithm_);
  connect(algorithm_, &QComboBox::activated, this, [this](int i) {
    if (refreshing_) return;
    const std::optional<SolverAlgorithm> a =
        solverAlgorithmFromString(algorithm_->itemData(i).toString().toStdString());
    if (!a || doc_->study().solver.algorithm == *a) return;
    doc_->edit("$.solver.algorithm", tr("Set the solver to %1").arg(algorithm_->itemText(i)),
               [&](Study& s) { s.solver.algorithm = *a; });
  });
  addField(
      solver, "$.solver.max_evaluations", tr("Max evaluations"), {}, true,
      [](const Study& s) { return s.solver.max_evaluations; },
      [](Study& s, double v) { s.solver.max_evaluations = static_cast<int>(v); });
  addField(
      solver, "$.solver.ftol_rel", tr("ftol_rel"), {}, false,
      [](const Study& s) { return s.solver.ftol_rel; },
      [](Study& s, double v) { s.solver.ftol_rel = v; });
  addField(
      solver, "$.solver.xtol_rel", tr("xtol_rel"), {}, false,
      [](const Study& s) { return s.solver.xtol_rel; },
      [](Study& s, double v) { s.solver.xtol_rel = v; });
  addField(
      solver, "$.solver.feasibility_tolerance", tr("Feasibility tolerance"), {}, false,
      [](const Study& s) { return s.solver.feasibility_tolerance; },
      [](Study& s, double v) { s.solver.feasibility_tolerance = v; });
  addField(
      solver, "$.solver.subproblem_rows", tr("Subproblem rows"), {}, true,
      [](const Study& s) { return s.solver.subproblem_rows; },
      [](Study& s, double v) { s.solver.subproblem_rows = static_cast<int>(v); },
      tr("SLSQP only: how many constraint rows its subproblem sees, the most nearly active "
         "ones, re-chosen every iteration; 0: every row.\nFaster (250: the paper solve about "
         "6x), but from a cold start it can end at another local optimum."));

  auto* jbox = new QGroupBox(tr("Joint limits (URDF defaults; overrides in bold)"), body);
  auto* jl = new QVBoxLayout(jbox);
  {
    QSettings settings;
    units_.angle = settings.value("editor/angleUnit").toString() == QLatin1String("deg")
                       ? AngleUnit::Degree
                       : AngleUnit::Radian;
    const QString rate = settings.value("editor/rateUnit").toString();
    units_.rate = rate == QLatin1String("rpm")     ? RateUnit::Rpm
                  : rate == QLatin1String("deg/s") ? RateUnit::DegreePerSecond
                                                   : RateUnit::RadianPerSecond;
  }
  auto* tools = new QHBoxLayout;
  tools->setContentsMargins(0, 0, 0, 0);
  // A tool button that opens its menu.
  auto menuButton = [&](const char* name, const QString& text, const QString& tooltip) {
    auto* b = new QToolButton(jbox);
    b->setObjectName(name);
    b->setText(text);
    b->setPopupMode(QToolButton::InstantPopup);
    b->setToolTip(tooltip);
    b->setMenu(new QMenu(b));
    tools->addWidget(b);
    return b;
  };
  QToolButton* set_all = menuButton("setForAllJoints", tr("Set for all joints"),
                                    tr("One limit of every leg joint at once (one undo step)"));
  for (int c = 0; c < kReset; ++c) {
    addEntry(set_all->menu(), tr("%1…").arg(columnName(c)), this, [this, c] {
      askForAllJoints(c, joints_->item(0, c) ? joints_->item(0, c)->text() : QString());
    });
  }
  QToolButton* mirror = menuButton("mirrorLimits", tr("Mirror"),
                                   tr("Give one leg the mirror image of the other's limits"));
  addEntry(mirror->menu(), tr("Left leg → right leg"), this, [this] { mirrorLimits(true); });
  addEntry(mirror->menu(), tr("Right leg → left leg"), this, [this] { mirrorLimits(false); });
  tools->addStretch(1);
  angle_unit_ = new QComboBox(jbox);
  angle_unit_->setObjectName("angleUnit");
  angle_unit_->addItems({"rad", "deg"});
  angle_unit_->setToolTip(tr("Angles shown in"));
  angle_unit_->setCurrentIndex(units_.angle == AngleUnit::Degree ? 1 : 0);
  tools->addWidget(angle_unit_);
  rate_unit_ = new QComboBox(jbox);
  rate_unit_->setObjectName("rateUnit");
  rate_unit_->addItems({"rad/s", "rpm", "deg/s"});
  rate_unit_->setToolTip(tr("Joint speeds shown in"));
  rate_unit_->setCurrentIndex(static_cast<int>(units_.rate));
  tools->addWidget(rate_unit_);
  auto units_changed = [this] {
    LimitUnits u;
    u.angle = angle_unit_->currentIndex() == 1 ? AngleUnit::Degree : AngleUnit::Radian;
    u.rate = static_cast<RateUnit>(std::clamp(rate_unit_->currentIndex(), 0, 2));
    setLimitUnits(u);
  };
  connect(angle_unit_, &QComboBox::currentIndexChanged, this, units_changed);
  connect(rate_unit_, &QComboBox::currentIndexChanged, this, units_changed);
  jl->addLayout(tools);

  joints_ = new QTableWidget(12, kColumns, jbox);
  joints_->setItemDelegate(new LimitDelegate(joints_));
  joints_->setSelectionMode(QAbstractItemView::ExtendedSelection);
  joints_->setSelectionBehavior(QAbstractItemView::SelectItems);
  joints_->setContextMenuPolicy(Qt::CustomContextMenu);
  joints_->setToolTip(
      tr("Select several cells and type once to set them all; Delete: back to the URDF; "
         "Ctrl+C / Ctrl+V: copy and paste; right-click for more. A value may name its unit: "
         "30 rpm, 90°, 1.5 N·m."));
  joints_->installEventFilter(this);
  connect(joints_, &QWidget::customContextMenuRequested, this, &StudyEditor::showJointMenu);
  joints_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  // The table is as tall and as wide as its cells: the dock scrolls, not the table inside it.
  joints_->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  joints_->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  joints_->setSizeAdjustPolicy(QAbstractScrollArea::AdjustToContents);
  joints_->setSizePolicy(QSizePolicy::Minimum, QSizePolicy::Fixed);
  updateJointHeaders();
  jl->addWidget(joints_);
  joint_message_ = new QLabel(jbox);
  joint_message_->setWordWrap(true);
  joint_message_->setStyleSheet("color: #b00020");
  jl->addWidget(joint_message_);
  joint_note_ = new QLabel(jbox);
  joint_note_->setObjectName("jointNote");
  joint_note_->setWordWrap(true);
  joint_note_->hide();
  jl->addWidget(joint_note_);
  layout->addWidget(jbox);

  // Everything that is not a leg: held at a posture, its subtree merged into the link it
  // hangs from (model.locked_joints). Hidden for a robot with nothing locked.
  locked_box_ = new QGroupBox(tr("Locked joints (held at a posture; their masses merged)"), body);
  auto* ll = new QVBoxLayout(locked_box_);
  locked_ = new QTableWidget(0, kLockedColumns, locked_box_);
  locked_->setObjectName("lockedTable");
  locked_->setHorizontalHeaderLabels({tr("posture (rad, m)"), tr("merged (kg)"), tr("from")});
  locked_->setWordWrap(false);
  locked_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  locked_->horizontalHeader()->setStretchLastSection(true);
  locked_->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  locked_->setSizeAdjustPolicy(QAbstractScrollArea::AdjustToContents);
  locked_->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Fixed);
  ll->addWidget(locked_);
  locked_message_ = new QLabel(locked_box_);
  locked_message_->setWordWrap(true);
  locked_message_->setStyleSheet("color: #b00020");
  ll->addWidget(locked_message_);
  layout->addWidget(locked_box_);
  layout->addStretch(1);
  connect(joints_, &QTableWidget::itemChanged, this, &StudyEditor::onCellChanged);
  connect(locked_, &QTableWidget::itemChanged, this, &StudyEditor::onLockedChanged);

  connect(doc_, &StudyDocument::studyChanged, this, [this] {
    if (!refreshing_) refresh();
  });
  // Save As names another file: the header follows.
  connect(doc_, &StudyDocument::pathChanged, this, [this] { refreshModelLabel(); });
  refresh();
}

void StudyEditor::addField(QFormLayout* form, const QString& key, const QString& label,
                           const QString& unit, bool integer,
                           std::function<double(const Study&)> get,
                           std::function<void(Study&, double)> set, const QString& tooltip) {
  Field f;
  f.integer = integer;
  f.label = label;
  f.get = std::move(get);
  f.set = std::move(set);
  auto* row = new QWidget(this);
  auto* h = new QVBoxLayout(row);
  h->setContentsMargins(0, 0, 0, 0);
  h->setSpacing(1);
  auto* line = new QWidget(row);
  auto* lh = new QHBoxLayout(line);
  lh->setContentsMargins(0, 0, 0, 0);
  f.edit = new QLineEdit(line);
  f.edit->setObjectName(key);
  f.edit->setToolTip(tooltip.isEmpty() ? key : tooltip + "\n" + key);
  lh->addWidget(f.edit, 1);
  if (!unit.isEmpty()) lh->addWidget(new QLabel(unit, line));
  h->addWidget(line);
  f.message = new QLabel(row);
  f.message->setWordWrap(true);
  f.message->setStyleSheet("color: #b00020");
  f.message->hide();
  h->addWidget(f.message);
  form->addRow(label, row);
  fields_.insert(key, f);
  field_order_ << key;
  connect(f.edit, &QLineEdit::textEdited, this, [this, key] { onFieldEdited(key); });
}

QLineEdit* StudyEditor::field(const QString& key) const {
  auto it = fields_.find(key);
  return it == fields_.end() ? nullptr : it->edit;
}

QLabel* StudyEditor::messageLabel(const QString& key) const {
  auto it = fields_.find(key);
  return it == fields_.end() ? nullptr : it->message;
}

void StudyEditor::setError(const QString& key, const QString& message) {
  const bool was_valid = isValid();
  if (message.isEmpty()) {
    errors_.remove(key);
  } else {
    errors_.insert(key, message);
  }
  auto it = fields_.find(key);
  if (it != fields_.end()) {
    it->message->setText(message);
    it->message->setToolTip(message.isEmpty() ? QString() : key);  // the study file's key
    it->message->setVisible(!message.isEmpty());
    it->edit->setStyleSheet(
        message.isEmpty()
            ? QString()
            : QStringLiteral("QLineEdit { border: 1px solid #b00020; background: #fff0f0; }"));
  }
  // A table's messages, under it: every refused cell of that table, one a line.
  for (const auto& [prefix, label] :
       {std::pair{QStringLiteral("$.model.locked_joints."), locked_message_},
        std::pair{QStringLiteral("$.joints."), joint_message_}}) {
    if (!key.startsWith(prefix)) continue;
    QStringList lines;
    for (auto e = errors_.cbegin(); e != errors_.cend(); ++e) {
      if (e.key().startsWith(prefix)) lines << e.value();
    }
    lines.sort();
    label->setText(lines.join('\n'));
  }
  if (was_valid != isValid()) Q_EMIT validityChanged(isValid());
  Q_EMIT errorsChanged();
}

QString StudyEditor::nameOf(const QString& key) const {
  if (auto it = fields_.find(key); it != fields_.end()) return it->label;
  static const QRegularExpression joint(QStringLiteral(
      R"(^\$\.joints\.(.+)\.(lower_rad|upper_rad|velocity_radps|effort_Nm|reset)$)"));
  static const QRegularExpression joint_only(QStringLiteral(R"(^\$\.joints\.(.+)$)"));
  if (const auto m = joint.match(key); m.hasMatch()) {
    const QString f = m.captured(2);
    const QString what = f == QLatin1String("lower_rad")        ? tr("lower limit")
                         : f == QLatin1String("upper_rad")      ? tr("upper limit")
                         : f == QLatin1String("velocity_radps") ? tr("velocity limit")
                         : f == QLatin1String("effort_Nm")      ? tr("effort limit")
                         : f == QLatin1String("reset")          ? tr("limits")
                                                                : f;
    return m.captured(1) + " " + what;
  }
  if (const auto m = joint_only.match(key); m.hasMatch()) return m.captured(1) + tr(" limits");
  static const QRegularExpression locked(QStringLiteral(R"(^\$\.model\.locked_joints\.(.+)$)"));
  if (const auto m = locked.match(key); m.hasMatch()) return m.captured(1) + tr(" posture");
  if (key == QLatin1String("$.initial_guess")) return tr("The initial guess");
  return key.startsWith(QLatin1String("$.")) ? key.mid(2) : key;
}

QString StudyEditor::inWords(const QString& key, const QString& message,
                             const QString& typed) const {
  QString rest = message;
  QString name = nameOf(key);
  bool same = true;  // the message is about this entry (not about another it conflicts with)
  // The engine names the entry by its key, with or without "$.", sometimes after the file it
  // read ("…/robot.urdf: model.locked_joints.waist_yaw: 2 is outside …"); or it names another
  // entry this one conflicts with.
  const QString bare = (key.startsWith(QLatin1String("$.")) ? key.mid(2) : key) + ": ";
  static const QRegularExpression lead(QStringLiteral(R"(^(\$\.[^:\s]+): )"));
  if (const qsizetype at = rest.indexOf(bare); at >= 0) {
    rest = rest.mid(at + bare.size());
  } else if (const auto m = lead.match(rest); m.hasMatch()) {
    same = m.captured(1) == key;
    name = nameOf(m.captured(1));
    rest = rest.mid(m.capturedLength());
  }
  QString shown = typed.trimmed();
  if (shown.startsWith('-')) shown.replace(0, 1, QChar(0x2212));  // a minus sign, not a hyphen
  auto you = [&](const QString& engine_value) {
    return tr("; you typed %1").arg(same && !shown.isEmpty() ? shown : engine_value);
  };
  static const QRegularExpression range(
      QStringLiteral(R"(^(\S+) is out of range: expected (>=|>) (\S+)(?: and <= (\S+))?$)"));
  if (const auto r = range.match(rest); r.hasMatch()) {
    QString text =
        tr("%1 must be %2 %3")
            .arg(name,
                 r.captured(2) == QLatin1String(">=") ? QStringLiteral("≥") : QStringLiteral(">"),
                 r.captured(3));
    if (!r.captured(4).isEmpty() && r.captured(4).toDouble() < 1e5)
      text += tr(" and ≤ %1").arg(r.captured(4));
    return text + you(r.captured(1));
  }
  static const QRegularExpression integer_range(
      QStringLiteral(R"(^(\S+) is out of range: expected (\S+) to (\S+)$)"));
  if (const auto r = integer_range.match(rest); r.hasMatch()) {
    return tr("%1 must be a whole number from %2 to %3").arg(name, r.captured(2), r.captured(3)) +
           you(r.captured(1));
  }
  return name + ": " + rest;
}

QString StudyEditor::firstErrorKey() const {
  for (const QString& k : field_order_) {
    if (errors_.contains(k)) return k;
  }
  QStringList keys = errors_.keys();
  keys.sort();
  return keys.isEmpty() ? QString() : keys.first();
}

void StudyEditor::focusEntry(const QString& key) {
  QWidget* target = nullptr;
  if (auto it = fields_.find(key); it != fields_.end()) {
    target = it->edit;
    it->edit->selectAll();
  } else if (auto c = refused_cells_.find(key); c != refused_cells_.end()) {
    joints_->setCurrentItem(c.value());
    joints_->scrollToItem(c.value());
    target = joints_;
  } else if (key.startsWith(QLatin1String("$.model.locked_joints."))) {
    target = locked_;
  } else if (key.startsWith(QLatin1String("$.joints."))) {
    target = joints_;
  }
  if (!target) return;
  // The editor sits in a scroll area (the dock): bring the entry into view.
  for (QWidget* p = parentWidget(); p; p = p->parentWidget()) {
    if (auto* area = qobject_cast<QScrollArea*>(p)) {
      area->ensureWidgetVisible(target);
      break;
    }
  }
  if (auto* area = findChild<QScrollArea*>()) area->ensureWidgetVisible(target);
  target->setFocus(Qt::OtherFocusReason);
}

void StudyEditor::onFieldEdited(const QString& key) {
  Field& f = fields_[key];
  double v = 0;
  QString why;
  if (!parseNumber(f.edit->text(), f.integer, v, why)) {
    setError(key, inWords(key, why, f.edit->text()));
    return;
  }
  const bool imposed = key == "$.speed.imposed_mps";
  if (imposed && !imposed_check_->isChecked()) return;
  if (imposed && !(v > 0)) {  // 0 would mean "free": refuse it here rather than switch modes
    setError(key, inWords(key, tr("$.speed.imposed_mps: %1 is out of range: expected > 0").arg(v),
                          f.edit->text()));
    return;
  }
  refreshing_ = true;
  const QString error = doc_->edit(key, tr("Edit %1").arg(f.label), [&](Study& s) { f.set(s, v); });
  refreshing_ = false;
  setError(key, error.isEmpty() ? QString() : inWords(key, error, f.edit->text()));
  if (error.isEmpty()) retryRefused(key);
}

void StudyEditor::retryRefused(const QString& changed) {
  // A value refused because of another one (lower above upper, …) may fit now: try the
  // other refused entries again, as typed.
  if (retrying_) return;
  retrying_ = true;
  const QStringList keys = errors_.keys();
  for (const QString& k : keys) {
    if (k == changed || !errors_.contains(k)) continue;
    if (fields_.contains(k)) {
      onFieldEdited(k);
    } else if (auto it = refused_cells_.find(k); it != refused_cells_.end()) {
      onCellChanged(it.value());
    }
  }
  retrying_ = false;
}

void StudyEditor::onCellChanged(QTableWidgetItem* item) {
  if (refreshing_ || item->column() >= kReset) return;
  const int row = item->row(), col = item->column();
  // Typed into one of several selected cells: the value goes into all of them.
  if (!retrying_ && item->isSelected()) {
    const QList<QTableWidgetItem*> selected = selectedLimitCells();
    if (selected.size() > 1) {
      QList<CellText> cells;
      for (const QTableWidgetItem* c : selected)
        cells.append({c->row(), c->column(), item->text()});
      if (!setCells(cells).isEmpty()) refreshJoints();  // refused: the study's values back
      return;
    }
  }
  const std::string joint = doc_->prepared().chain().joints()[row].name;
  const QString key =
      QStringLiteral("$.joints.%1.%2").arg(QString::fromStdString(joint), kJointKeys[col]);
  double v = 0;
  QString why;
  auto mark = [&](const QString& message) {
    refreshing_ = true;
    item->setBackground(message.isEmpty() ? QBrush() : QBrush(QColor(255, 230, 230)));
    item->setToolTip(message);
    refreshing_ = false;
    setError(key, message.isEmpty() ? QString() : inWords(key, message, item->text()));
  };
  if (!parseLimit(item->text(), quantityOf(col), units_, v, why)) {
    mark(why);
    refused_cells_.insert(key, item);
    return;
  }
  refreshing_ = true;
  const QString error = doc_->edit(key, tr("Edit %1").arg(nameOf(key)),
                                   [&](Study& s) { overrideField(s.joints[joint], col) = v; });
  refreshing_ = false;
  mark(error);
  if (error.isEmpty()) {
    refused_cells_.remove(key);
    retryRefused(
        key);  // before the refresh, which would put the study's values back in those cells
    refreshJoints();
  } else {
    refused_cells_.insert(key, item);
  }
}

QList<QTableWidgetItem*> StudyEditor::selectedLimitCells() const {
  QList<QTableWidgetItem*> cells;
  for (QTableWidgetItem* c : joints_->selectedItems()) {
    if (c->column() < kReset) cells.append(c);
  }
  std::sort(cells.begin(), cells.end(), [](const QTableWidgetItem* a, const QTableWidgetItem* b) {
    return std::pair(a->row(), a->column()) < std::pair(b->row(), b->column());
  });
  return cells;
}

void StudyEditor::setJointNote(const QString& text, bool refused) {
  joint_note_->setText(text);
  joint_note_->setStyleSheet(refused ? QStringLiteral("color: #b00020")
                                     : QStringLiteral("color: #455a64"));
  joint_note_->setVisible(!text.isEmpty());
}

QString StudyEditor::applyCells(const std::vector<CellChange>& changes,
                                const QString& description) {
  const StanceChain& chain = doc_->prepared().chain();
  const int steps_before = doc_->undoStack()->index();
  refreshing_ = true;
  const QString error =
      doc_->edit(QStringLiteral("$.joints.*#%1").arg(++bulk_serial_), description, [&](Study& s) {
        for (const CellChange& c : changes) {
          const std::string& joint = chain.joints()[static_cast<std::size_t>(c.row)].name;
          overrideField(s.joints[joint], c.column) = c.si;
          const JointLimitOverride& o = s.joints[joint];
          if (!o.lower_rad && !o.upper_rad && !o.velocity_radps && !o.effort_Nm)
            s.joints.erase(joint);
        }
      });
  refreshing_ = false;
  if (!error.isEmpty()) {
    // The engine names the entry it refused: say it in words, after what was asked.
    static const QRegularExpression lead(QStringLiteral(R"(^(?:\$\.)?(\w+\.[^:\s]+): )"));
    const auto m = lead.match(error);
    const QString words =
        m.hasMatch() ? inWords(QStringLiteral("$.") + m.captured(1), error, {}) : error;
    setJointNote(tr("%1: refused, nothing changed. %2").arg(description, words), true);
    return words;
  }
  // The cells set hold their values now: no refused text of theirs is kept.
  for (const CellChange& c : changes) {
    const QString key =
        QStringLiteral("$.joints.%1.%2")
            .arg(QString::fromStdString(chain.joints()[static_cast<std::size_t>(c.row)].name),
                 kJointKeys[c.column]);
    refused_cells_.remove(key);
    if (errors_.contains(key)) setError(key, {});
  }
  setJointNote(doc_->undoStack()->index() == steps_before
                   ? tr("Nothing to change: %1 is what the study has already.").arg(description)
                   : description + ".",
               false);
  retryRefused({});  // another refused entry may fit now (lower under a raised upper, …)
  refreshJoints();
  return {};
}

std::pair<double, bool> StudyEditor::storedLimit(int row, int column) const {
  const auto& joint = doc_->prepared().chain().joints()[static_cast<std::size_t>(row)];
  const JointLimits& urdf = doc_->prepared().model().joints()[joint.urdf_joint].limits;
  if (const auto o = doc_->study().joints.find(joint.name); o != doc_->study().joints.end()) {
    if (const auto& v = overrideField(const_cast<JointLimitOverride&>(o->second), column))
      return {*v, true};
  }
  return {urdfLimit(urdf, column), false};
}

QString StudyEditor::setCells(const QList<CellText>& cells) {
  const StanceChain& chain = doc_->prepared().chain();
  std::vector<CellChange> changes;
  QStringList joints;
  QSet<int> columns;
  QSet<QString> values;
  for (const CellText& c : cells) {
    if (c.row < 0 || c.row >= 12 || c.column < 0 || c.column >= kReset) continue;
    const QString joint =
        QString::fromStdString(chain.joints()[static_cast<std::size_t>(c.row)].name);
    const QString key = QStringLiteral("$.joints.%1.%2").arg(joint, kJointKeys[c.column]);
    double v = 0;
    QString why;
    if (!parseLimit(c.text, quantityOf(c.column), units_, v, why)) {
      const QString words = inWords(key, why, c.text);
      setJointNote(tr("Nothing changed: %1").arg(words), true);
      return words;
    }
    // The text a cell shows (6 digits in a converted unit) stands for the value stored: pasted
    // back, or copied from a cell that shows the same, it keeps that value exactly.
    CellChange change{c.row, c.column, std::nullopt};
    const auto [stored, overridden] = storedLimit(c.row, c.column);
    if (c.text.trimmed() != formatLimit(stored, quantityOf(c.column), units_)) {
      change.si = v;
    } else if (overridden) {
      change.si = stored;
    }
    changes.push_back(change);
    if (!joints.contains(joint)) joints << joint;
    columns.insert(c.column);
    values.insert(formatLimit(v, quantityOf(c.column), units_) + " " +
                  unitSymbol(quantityOf(c.column), units_));
  }
  if (changes.empty()) return {};
  QString description;
  const QString who = joints.size() == 12  ? tr("all 12 joints")
                      : joints.size() <= 3 ? joints.join(", ")
                                           : tr("%1 joints").arg(joints.size());
  if (columns.size() == 1 && values.size() == 1) {
    description =
        tr("Set the %1 of %2 to %3").arg(columnName(*columns.begin()), who, *values.begin());
  } else {
    description = tr("Set %1 joint limits of %2").arg(changes.size()).arg(who);
  }
  return applyCells(changes, description);
}

QString StudyEditor::resetCells(const QList<QPair<int, int>>& cells) {
  std::vector<CellChange> changes;
  QStringList joints;
  const StanceChain& chain = doc_->prepared().chain();
  for (const auto& [row, column] : cells) {
    if (row < 0 || row >= 12 || column < 0 || column >= kReset) continue;
    changes.push_back({row, column, std::nullopt});
    const QString joint =
        QString::fromStdString(chain.joints()[static_cast<std::size_t>(row)].name);
    if (!joints.contains(joint)) joints << joint;
  }
  if (changes.empty()) return {};
  const QString who = joints.size() <= 3 ? joints.join(", ") : tr("%1 joints").arg(joints.size());
  return applyCells(
      changes,
      changes.size() == 1
          ? tr("Reset the %1 of %2 to the URDF's").arg(columnName(changes.front().column), who)
          : tr("Reset %1 limits of %2 to the URDF's").arg(changes.size()).arg(who));
}

QString StudyEditor::setForAllJoints(int column, const QString& text) {
  QList<CellText> cells;
  for (int row = 0; row < 12; ++row) cells.append({row, column, text});
  return setCells(cells);
}

QString StudyEditor::mirrorLimits(bool left_to_right) {
  const StanceChain& chain = doc_->prepared().chain();
  const Model& model = doc_->prepared().model();
  const Study& study = doc_->study();
  std::vector<std::string> names;
  for (const auto& j : chain.joints()) names.push_back(j.name);
  auto urdf = [&](std::size_t i) -> const JointLimits& {
    return model.joints()[chain.joints()[i].urdf_joint].limits;
  };
  // Joint i's mirror is chain joint 11 − i; their axes say how a range mirrors (σ = −1 for a
  // roll or yaw axis: [lo, hi] → [−hi, −lo]). Which leg is the left one, the names say.
  const Vector12d sigma = mirrorSigns(model, chain);
  std::vector<CellChange> changes;
  for (std::size_t i = 0; i < names.size(); ++i) {
    bool is_left = false;
    const std::size_t j = names.size() - 1 - i;
    if (mirrorJoint(names[i], names, &is_left) != names[j] || is_left != left_to_right) continue;
    const JointLimits& us = urdf(i);
    const JointLimits& ut = urdf(j);
    double src[4] = {us.lower_rad, us.upper_rad, us.velocity_radps, us.effort_Nm};
    if (const auto o = study.joints.find(names[i]); o != study.joints.end()) {
      for (int c = 0; c < kReset; ++c) {
        if (const auto& v = overrideField(const_cast<JointLimitOverride&>(o->second), c))
          src[c] = *v;
      }
    }
    const bool negated = sigma(static_cast<Eigen::Index>(i)) < 0;
    const double target[4] = {negated ? -src[kUpper] : src[kLower],
                              negated ? -src[kLower] : src[kUpper], src[kVelocity], src[kEffort]};
    const double target_urdf[4] = {ut.lower_rad, ut.upper_rad, ut.velocity_radps, ut.effort_Nm};
    for (int c = 0; c < kReset; ++c) {
      changes.push_back({static_cast<int>(j), c,
                         target[c] == target_urdf[c] ? std::nullopt : std::optional(target[c])});
    }
  }
  if (changes.empty()) {
    const QString why =
        tr("No left and right joints found by name (l_/r_, left/right, L_/R_, "
           "_l/_r): nothing to mirror.");
    setJointNote(why, true);
    return why;
  }
  return applyCells(changes, left_to_right ? tr("Mirror the left leg's limits onto the right leg")
                                           : tr("Mirror the right leg's limits onto the left leg"));
}

QString StudyEditor::selectionText() const {
  const QList<QTableWidgetItem*> cells = selectedLimitCells();
  if (cells.isEmpty()) return {};
  int top = 12, bottom = -1, left = kReset, right = -1;
  for (const QTableWidgetItem* c : cells) {
    top = std::min(top, c->row()), bottom = std::max(bottom, c->row());
    left = std::min(left, c->column()), right = std::max(right, c->column());
  }
  QStringList rows;
  for (int r = top; r <= bottom; ++r) {
    QStringList line;
    for (int c = left; c <= right; ++c) {
      const QTableWidgetItem* item = joints_->item(r, c);
      line << (item && item->isSelected() ? item->text() : QString());
    }
    rows << line.join('\t');
  }
  return rows.join('\n');
}

QString StudyEditor::pasteText(const QString& text) {
  QStringList lines = text.split('\n');
  while (!lines.isEmpty() && lines.last().trimmed().isEmpty()) lines.removeLast();
  if (lines.isEmpty()) return {};
  QList<QStringList> block;
  for (QString line : lines) block.append(line.remove('\r').split('\t'));
  const QList<QTableWidgetItem*> selected = selectedLimitCells();
  QList<CellText> cells;
  if (block.size() == 1 && block.front().size() == 1) {
    QList<QTableWidgetItem*> targets = selected;
    if (targets.isEmpty() && joints_->currentItem() && joints_->currentItem()->column() < kReset)
      targets.append(joints_->currentItem());
    for (const QTableWidgetItem* c : targets)
      cells.append({c->row(), c->column(), block.front().front()});
  } else {
    int top = 12, left = kReset;
    for (const QTableWidgetItem* c : selected) {
      top = std::min(top, c->row());
      left = std::min(left, c->column());
    }
    if (selected.isEmpty() && joints_->currentItem())
      top = joints_->currentRow(), left = joints_->currentColumn();
    if (top >= 12 || left >= kReset) return {};
    for (int r = 0; r < block.size(); ++r) {
      for (int c = 0; c < block[r].size(); ++c) {
        if (block[r][c].trimmed().isEmpty()) continue;  // an empty cell of the block: kept
        if (top + r >= 12 || left + c >= kReset) {
          const QString why =
              tr("The pasted block (%1 × %2) does not fit at %3's %4")
                  .arg(block.size())
                  .arg(block[r].size())
                  .arg(QString::fromStdString(
                           doc_->prepared().chain().joints()[static_cast<std::size_t>(top)].name),
                       columnName(left));
          setJointNote(tr("Nothing pasted: %1.").arg(why), true);
          return why;
        }
        cells.append({top + r, left + c, block[r][c]});
      }
    }
  }
  return setCells(cells);
}

void StudyEditor::setLimitUnits(LimitUnits units) {
  // A refused cell keeps what was typed: in the unit it was typed in, which it now names.
  for (auto it = refused_cells_.begin(); it != refused_cells_.end(); ++it) {
    QTableWidgetItem* item = it.value();
    const int column = item->column();
    if (column >= kReset || namesUnit(item->text())) continue;
    const QString text = item->text().trimmed() + " " + unitSymbol(quantityOf(column), units_);
    refreshing_ = true;
    item->setText(text);
    refreshing_ = false;
  }
  units_ = units;
  {
    const QSignalBlocker a(angle_unit_), b(rate_unit_);
    angle_unit_->setCurrentIndex(units.angle == AngleUnit::Degree ? 1 : 0);
    rate_unit_->setCurrentIndex(static_cast<int>(units.rate));
  }
  QSettings settings;
  settings.setValue("editor/angleUnit", unitSymbol(LimitQuantity::Angle, units));
  settings.setValue("editor/rateUnit", unitSymbol(LimitQuantity::Rate, units));
  updateJointHeaders();
  refreshJoints();
}

void StudyEditor::updateJointHeaders() {
  joints_->setHorizontalHeaderLabels(
      {tr("lower\n(%1)").arg(unitSymbol(LimitQuantity::Angle, units_)),
       tr("upper\n(%1)").arg(unitSymbol(LimitQuantity::Angle, units_)),
       tr("velocity\n(%1)").arg(unitSymbol(LimitQuantity::Rate, units_)),
       tr("effort\n(%1)").arg(unitSymbol(LimitQuantity::Torque, units_)), QString()});
}

void StudyEditor::fitJointTable() {
  // As tall as its rows: no scroll bar of its own inside the dock's.
  for (QTableWidget* t : {joints_, locked_}) {
    const int header =
        std::max(t->horizontalHeader()->height(), t->horizontalHeader()->sizeHint().height());
    t->setFixedHeight(header + t->verticalHeader()->length() + 2 * t->frameWidth() + 1);
  }
}

void StudyEditor::askForAllJoints(int column, const QString& suggestion) {
  bool ok = false;
  const QString text =
      QInputDialog::getText(this, tr("Set for all joints"),
                            tr("The %1 of all 12 leg joints, in %2 (or type a unit):")
                                .arg(columnName(column), unitSymbol(quantityOf(column), units_)),
                            QLineEdit::Normal, suggestion, &ok);
  if (ok) setForAllJoints(column, text);
}

void StudyEditor::showJointMenu(const QPoint& at) {
  QTableWidgetItem* under = joints_->itemAt(at);
  const int column = under ? under->column() : joints_->currentColumn();
  QMenu menu(this);
  const QList<QTableWidgetItem*> selected = selectedLimitCells();
  if (column >= 0 && column < kReset) {
    addEntry(&menu, tr("Set the %1 of all joints…").arg(columnName(column)), this, [this, column] {
      askForAllJoints(column, joints_->currentItem() ? joints_->currentItem()->text() : QString());
    });
  }
  QAction* reset = addEntry(&menu, tr("Reset the selected cells to the URDF"), this,
                            [this] { resetSelection(); });
  reset->setShortcut(QKeySequence::Delete);
  reset->setEnabled(!selected.isEmpty());
  menu.addSeparator();
  QAction* copy = addEntry(&menu, tr("Copy"), this, [this] { copySelection(); });
  copy->setShortcut(QKeySequence::Copy);
  copy->setEnabled(!selected.isEmpty());
  QAction* paste =
      addEntry(&menu, tr("Paste"), this, [this] { pasteText(QApplication::clipboard()->text()); });
  paste->setShortcut(QKeySequence::Paste);
  menu.addSeparator();
  addEntry(&menu, tr("Mirror left leg → right leg"), this, [this] { mirrorLimits(true); });
  addEntry(&menu, tr("Mirror right leg → left leg"), this, [this] { mirrorLimits(false); });
  menu.exec(joints_->viewport()->mapToGlobal(at));
}

void StudyEditor::copySelection() const {
  if (const QString text = selectionText(); !text.isEmpty())
    QApplication::clipboard()->setText(text);
}

void StudyEditor::resetSelection() {
  QList<QPair<int, int>> cells;
  for (const QTableWidgetItem* c : selectedLimitCells()) cells.append({c->row(), c->column()});
  resetCells(cells);
}

bool StudyEditor::eventFilter(QObject* watched, QEvent* event) {
  // (While a cell is being edited its editor has the keys: they do not reach the table.)
  if (watched == joints_ && event->type() == QEvent::KeyPress) {
    auto* key = static_cast<QKeyEvent*>(event);
    if (key->matches(QKeySequence::Copy)) {
      copySelection();
      return true;
    }
    if (key->matches(QKeySequence::Paste)) {
      pasteText(QApplication::clipboard()->text());
      return true;
    }
    if (key->key() == Qt::Key_Delete || key->key() == Qt::Key_Backspace) {
      resetSelection();
      return true;
    }
  }
  return QWidget::eventFilter(watched, event);
}

void StudyEditor::onLockedChanged(QTableWidgetItem* item) {
  if (refreshing_ || item->column() != kPosture) return;
  const std::string joint = item->data(Qt::UserRole).toString().toStdString();
  const QString key = QStringLiteral("$.model.locked_joints.%1").arg(QString::fromStdString(joint));
  auto mark = [&](const QString& message) {
    refreshing_ = true;
    item->setBackground(message.isEmpty() ? QBrush() : QBrush(QColor(255, 230, 230)));
    item->setToolTip(message);
    refreshing_ = false;
    setError(key, message.isEmpty() ? QString() : inWords(key, message, item->text()));
  };
  double v = 0;
  QString why;
  if (!parseNumber(item->text(), false, v, why)) {
    mark(why);
    return;
  }
  refreshing_ = true;
  // The model is prepared again with the new posture (its merged inertias change): refused
  // postures (outside the joint's range) keep the study as it was.
  QString error =
      doc_->edit(key, tr("Set the locked posture of %1").arg(QString::fromStdString(joint)),
                 [&](Study& s) { s.biped.locked_joints[joint] = v; });
  // The half step needs the robot to be its own mirror image, so one arm moved alone is
  // refused; its mirror joint moves with it, by the value (+v or −v, as the axes mirror) that
  // the engine's symmetry check accepts.
  if (!error.isEmpty() && error.contains("symmetric")) {
    std::vector<std::string> names;
    for (const LockedJoint& l : doc_->prepared().biped().locked) names.push_back(l.name);
    const std::string other = mirrorJoint(joint, names);
    for (double sign : {1.0, -1.0}) {
      if (other.empty()) break;
      const QString paired =
          doc_->edit(key,
                     tr("Set the locked posture of %1 and of its mirror %2")
                         .arg(QString::fromStdString(joint), QString::fromStdString(other)),
                     [&](Study& s) {
                       s.biped.locked_joints[joint] = v;
                       s.biped.locked_joints[other] = sign * v;
                     });
      if (paired.isEmpty()) {
        error.clear();
        break;
      }
    }
  }
  refreshing_ = false;
  mark(error);
  if (error.isEmpty()) refreshLocked();
}

void StudyEditor::refreshLocked() {
  refreshing_ = true;
  const std::vector<LockedJoint>& locked = doc_->prepared().biped().locked;
  locked_box_->setVisible(!locked.empty());
  locked_->setRowCount(static_cast<int>(locked.size()));
  QStringList names;
  for (int i = 0; i < static_cast<int>(locked.size()); ++i) {
    const LockedJoint& l = locked[static_cast<std::size_t>(i)];
    names << QString::fromStdString(l.name);
    const QString key =
        QStringLiteral("$.model.locked_joints.%1").arg(QString::fromStdString(l.name));
    auto cell = [&](int c) {
      QTableWidgetItem* item = locked_->item(i, c);
      if (!item) {
        item = new QTableWidgetItem;
        locked_->setItem(i, c, item);
      }
      return item;
    };
    QTableWidgetItem* posture = cell(kPosture);
    posture->setData(Qt::UserRole, QString::fromStdString(l.name));
    // A mimic joint follows its leader and the free base is not a posture: shown, not edited.
    const bool editable = l.source.rfind("mimics", 0) != 0 && l.type != JointType::Floating &&
                          l.type != JointType::Planar;
    posture->setFlags(editable ? (Qt::ItemIsSelectable | Qt::ItemIsEnabled | Qt::ItemIsEditable)
                               : Qt::ItemIsEnabled);
    if (!errors_.contains(key)) {
      posture->setText(formatNumber(l.value, false));
      posture->setBackground(QBrush());
    }
    const bool set = doc_->study().biped.locked_joints.count(l.name) > 0;
    QFont f = posture->font();
    f.setBold(set);
    posture->setFont(f);
    posture->setToolTip((l.type == JointType::Prismatic ? tr("m") : tr("rad")) + ", " +
                        QString::fromStdString(l.source));
    QTableWidgetItem* mass = cell(kMerged);
    mass->setText(QString::number(l.merged_mass_kg, 'f', 3));
    mass->setFlags(Qt::ItemIsEnabled);
    QTableWidgetItem* from = cell(kFrom);
    from->setText(QString::fromStdString(l.source + "; into '" + l.hangs_from + "'"));
    from->setFlags(Qt::ItemIsEnabled);
  }
  locked_->setVerticalHeaderLabels(names);
  fitJointTable();
  refreshing_ = false;
}

void StudyEditor::resetJoint(int row) {
  const std::string joint = doc_->prepared().chain().joints()[row].name;
  if (!doc_->study().joints.count(joint)) return;
  const QString error =
      doc_->edit(QStringLiteral("$.joints.%1.reset").arg(QString::fromStdString(joint)),
                 tr("Reset %1 to its URDF limits").arg(QString::fromStdString(joint)),
                 [&](Study& s) { s.joints.erase(joint); });
  for (const char* k : kJointKeys) {
    const QString key = QStringLiteral("$.joints.%1.%2").arg(QString::fromStdString(joint), k);
    setError(key, {});
    refused_cells_.remove(key);
  }
  if (!error.isEmpty())
    setError(QStringLiteral("$.joints.%1.reset").arg(QString::fromStdString(joint)), error);
}

void StudyEditor::refresh() {
  setJointNote({}, false);  // another study, or undo/redo: the last bulk edit's note is old
  refreshing_ = true;
  const Study& s = doc_->study();
  const QStringList keys = errors_.keys();
  for (const QString& k : keys) setError(k, {});
  refused_cells_.clear();
  for (auto it = fields_.begin(); it != fields_.end(); ++it)
    it->edit->setText(formatNumber(it->get(s), it->integer));
  algorithm_->setCurrentIndex(s.solver.algorithm == SolverAlgorithm::Slsqp ? 1 : 0);
  imposed_check_->setChecked(s.problem.imposed_speed_mps > 0);
  fields_["$.speed.imposed_mps"].edit->setEnabled(s.problem.imposed_speed_mps > 0);
  refreshModelLabel();
  refreshing_ = false;
  refreshJoints();
  refreshLocked();
}

void StudyEditor::refreshModelLabel() {
  const QString urdf = QString::fromStdString(doc_->prepared().urdfPath());
  model_label_->setText(tr("<b>%1</b> — %2, stance on %3, %4 kg<br><small>%5</small>")
                            .arg(QString::fromStdString(doc_->prepared().model().name()),
                                 QFileInfo(doc_->path()).fileName(),
                                 QString::fromStdString(doc_->study().stance_sole))
                            .arg(doc_->prepared().chain().totalMass_kg(), 0, 'f', 3)
                            .arg(urdf.toHtmlEscaped()));
}

void StudyEditor::refreshJoints() {
  refreshing_ = true;
  const Study& s = doc_->study();
  const StanceChain& chain = doc_->prepared().chain();
  QStringList names;
  for (int i = 0; i < 12; ++i) names << QString::fromStdString(chain.joints()[i].name);
  joints_->setVerticalHeaderLabels(names);
  for (int i = 0; i < 12; ++i) {
    const std::string& name = chain.joints()[i].name;
    const JointLimits& urdf =
        doc_->prepared().model().joints()[chain.joints()[i].urdf_joint].limits;
    const auto ov = s.joints.find(name);
    for (int c = 0; c < kReset; ++c) {
      std::optional<double> o;
      if (ov != s.joints.end()) o = overrideField(const_cast<JointLimitOverride&>(ov->second), c);
      auto* item = joints_->item(i, c);
      if (!item) {
        item = new QTableWidgetItem;
        joints_->setItem(i, c, item);
      }
      const QString key =
          QStringLiteral("$.joints.%1.%2").arg(QString::fromStdString(name), kJointKeys[c]);
      if (refused_cells_.contains(key)) continue;  // keeps what was typed, marked, until it fits
      const LimitQuantity q = quantityOf(c);
      item->setText(formatLimit(o ? *o : urdfLimit(urdf, c), q, units_));
      QFont f = item->font();
      f.setBold(o.has_value());
      item->setFont(f);
      item->setBackground(o ? QBrush(QColor(255, 248, 200)) : QBrush());
      const QString unit = unitSymbol(q, units_);
      item->setToolTip(
          o ? tr("%1 %2, override (URDF: %3 %2)")
                  .arg(formatLimit(*o, q, units_), unit, formatLimit(urdfLimit(urdf, c), q, units_))
            : tr("%1 %2, URDF default").arg(item->text(), unit));
    }
    if (!joints_->cellWidget(i, kReset)) {
      auto* reset = new QToolButton(joints_);
      reset->setText(QStringLiteral("↺"));
      reset->setAutoRaise(true);
      reset->setObjectName(QStringLiteral("reset_%1").arg(QString::fromStdString(name)));
      reset->setToolTip(tr("Back to the URDF's limits for %1").arg(QString::fromStdString(name)));
      connect(reset, &QToolButton::clicked, this, [this, i] { resetJoint(i); });
      joints_->setCellWidget(i, kReset, reset);
    }
    joints_->cellWidget(i, kReset)->setEnabled(ov != s.joints.end());
  }
  fitJointTable();
  refreshing_ = false;
}

}  // namespace gs::ui
