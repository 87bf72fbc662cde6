#include "ui/widgets/study_document.hpp"

#include <QDir>
#include <QFileInfo>
#include <QUndoCommand>

#include <cmath>
#include <stdexcept>

#include "optim/gait_problem.hpp"

namespace gs::ui {
namespace {

class StudyEdit : public QUndoCommand {
 public:
  StudyEdit(StudyDocument* doc, Study before, Study after, const QString& text, int id)
      : QUndoCommand(text),
        doc_(doc),
        before_(std::move(before)),
        after_(std::move(after)),
        id_(id) {}
  void undo() override { doc_->setStudyFromUndo(before_); }
  void redo() override { doc_->setStudyFromUndo(after_); }
  int id() const override { return id_; }
  bool mergeWith(const QUndoCommand* other) override {
    if (other->id() != id_) return false;
    after_ = static_cast<const StudyEdit*>(other)->after_;
    // Typed back to where it started: the step does nothing and leaves the stack.
    setObsolete(studyToJson(after_) == studyToJson(before_));
    return true;
  }

 private:
  StudyDocument* doc_;
  Study before_, after_;
  int id_;
};

/// The study inputs that change the model itself (the URDF, where its meshes are, the
/// locked postures, the soles, the payloads): a change re-prepares it.
bool modelInputsDiffer(const Study& a, const Study& b) {
  auto soles = [](const std::optional<SoleOverride>& x, const std::optional<SoleOverride>& y) {
    if (x.has_value() != y.has_value()) return false;
    return !x || (x->link == y->link && x->xyz_m == y->xyz_m && x->rpy_rad == y->rpy_rad &&
                  x->length_m == y->length_m && x->width_m == y->width_m);
  };
  auto payloads = [](const std::map<std::string, Payload>& x,
                     const std::map<std::string, Payload>& y) {
    return std::equal(x.begin(), x.end(), y.begin(), y.end(), [](const auto& p, const auto& q) {
      return p.first == q.first && p.second.link == q.second.link &&
             p.second.mass_kg == q.second.mass_kg && p.second.p_link_m == q.second.p_link_m;
    });
  };
  return a.urdf_path != b.urdf_path || a.package_paths != b.package_paths ||
         !payloads(a.biped.payloads, b.biped.payloads) || a.stance_sole != b.stance_sole ||
         a.biped.locked_joints != b.biped.locked_joints ||
         !soles(a.biped.right_sole, b.biped.right_sole) ||
         !soles(a.biped.left_sole, b.biped.left_sole);
}

/// "study: $.contact.friction_coefficient: …" → "$.contact.friction_coefficient: …".
QString withoutSource(const std::string& what, const std::string& source) {
  std::string s = what;
  if (s.rfind(source + ": ", 0) == 0) s = s.substr(source.size() + 2);
  return QString::fromStdString(s);
}

}  // namespace

StudyDocument::StudyDocument(QObject* parent) : QObject(parent) {
  connect(&undo_, &QUndoStack::cleanChanged, this,
          [this](bool clean) { Q_EMIT modifiedChanged(!clean); });
}

StudyDocument::~StudyDocument() = default;

QString StudyDocument::studyDir() const {
  return path_.isEmpty() ? QDir::currentPath() : QFileInfo(path_).absolutePath();
}

void StudyDocument::load(const QString& study_path) {
  const std::string p = QFileInfo(study_path).absoluteFilePath().toStdString();
  std::shared_ptr<const PreparedStudy> prepared =
      PreparedStudy::loadFile(p, {}, PreparedStudy::Purpose::Edit);  // throws, naming the file
  study_ = prepared->study();
  // In memory the model path is absolute (what the study resolved it to): undo steps and the
  // runs then never depend on which folder the study is saved in. save() writes it relative.
  study_.urdf_path = prepared->urdfPath();
  prepared_ = std::move(prepared);
  path_ = QString::fromStdString(p);
  undo_.clear();
  undo_.setClean();
  Q_EMIT pathChanged(path_);
  Q_EMIT studyChanged();
  Q_EMIT modifiedChanged(false);
}

void StudyDocument::save(const QString& study_path) {
  const QString abs = QFileInfo(study_path).absoluteFilePath();
  Study s = study_;
  // A relative model path is relative to the study's folder: keep it pointing at the same
  // URDF from the new folder.
  const QString urdf = QString::fromStdString(study_.resolvedUrdf(studyDir().toStdString()));
  s.urdf_path = QDir(QFileInfo(abs).absolutePath()).relativeFilePath(urdf).toStdString();
  saveStudyFile(s, abs.toStdString());  // atomic; throws naming the path
  if (abs != path_) {
    path_ = abs;
    Q_EMIT pathChanged(path_);
  }
  undo_.setClean();
}

QStringList StudyDocument::replaceModel(const QString& urdf_path) {
  Study s = study_;
  s.urdf_path = QFileInfo(urdf_path).absoluteFilePath().toStdString();
  s.initial_guess.reset();  // its length and meaning belong to the old model
  // Overrides survive for the joints the new model's chain has by the same name (a re-export
  // of the same robot, a moved file) and that its limits accept; the others are dropped, as
  // they would be refused.
  const std::map<std::string, JointLimitOverride> old = s.joints;
  s.joints.clear();
  std::shared_ptr<const PreparedStudy> prepared =
      PreparedStudy::prepare(s, studyDir().toStdString(), PreparedStudy::Purpose::Edit);  // throws
  QStringList dropped;
  for (const auto& [name, o] : old) {
    Study one = s;
    one.joints = {{name, o}};
    try {
      (void)one.limits(prepared->chain());
      s.joints.emplace(name, o);
    } catch (const std::invalid_argument&) {
      dropped << QString::fromStdString(name);
    }
  }
  if (!s.joints.empty())
    prepared = PreparedStudy::prepare(s, studyDir().toStdString(), PreparedStudy::Purpose::Edit);
  prepared_ = std::move(prepared);
  undo_.push(
      new StudyEdit(this, study_, s, tr("Open URDF %1").arg(QFileInfo(urdf_path).fileName()), -1));
  return dropped;
}

QString StudyDocument::check(const Study& candidate) const {
  const std::string source = "study";
  try {
    if (candidate.problem.imposed_speed_mps < 0 ||
        !std::isfinite(candidate.problem.imposed_speed_mps)) {
      return tr("$.speed.imposed_mps: %1 is out of range: expected > 0")
          .arg(candidate.problem.imposed_speed_mps);
    }
    const Study reparsed = parseStudy(studyToJson(candidate), source);
    if (!prepared_) return {};
    // A change of the model itself (a locked posture, …) is checked by preparing it, files
    // and all, as a run will.
    std::shared_ptr<const PreparedStudy> p = prepared_;
    if (modelInputsDiffer(candidate, study_))
      p = PreparedStudy::prepare(candidate, studyDir().toStdString(), PreparedStudy::Purpose::Edit);
    const JointLimitSet limits = reparsed.limits(p->chain());
    const GaitProblem problem(p->model(), p->chain(), reparsed.problem, limits);
    if (candidate.initial_guess && static_cast<int>(candidate.initial_guess->size()) !=
                                       problem.parametrization().parameterCount()) {
      return tr("$.initial_guess: %1 numbers, expected %2 for this timing")
          .arg(candidate.initial_guess->size())
          .arg(problem.parametrization().parameterCount());
    }
  } catch (const std::exception& e) {
    return withoutSource(e.what(), source);
  }
  return {};
}

QString StudyDocument::edit(const QString& key, const QString& description,
                            const std::function<void(Study&)>& change) {
  Study after = study_;
  change(after);
  const QString error = check(after);
  if (!error.isEmpty()) return error;
  if (studyToJson(after) == studyToJson(study_)) return {};  // no change: no undo step
  undo_.push(new StudyEdit(this, study_, std::move(after), description,
                           static_cast<int>(qHash(key) & 0x3fffffff)));
  return {};
}

void StudyDocument::setStudyFromUndo(const Study& s) {
  const bool model_changed = modelInputsDiffer(s, study_);
  study_ = s;
  if (model_changed) {
    try {
      prepared_ =
          PreparedStudy::prepare(study_, studyDir().toStdString(), PreparedStudy::Purpose::Edit);
    } catch (const std::exception& e) {
      // The model was loadable when this state was current; its files changed since. The
      // next run fails with the same message.
      Q_EMIT modelProblem(QString::fromStdString(e.what()));
    }
  }
  Q_EMIT studyChanged();
}

}  // namespace gs::ui
