#pragma once
// A study made ready to solve: its model loaded (URDF and meshes checked), the stance chain
// built, the joint limits with the study's overrides, the gait problem posed. What the CLI
// and the app both hold for a study; built all at once or not at all.

#include <memory>
#include <optional>
#include <string>

#include "io/study.hpp"
#include "model/symmetry.hpp"

namespace gs {

class PreparedStudy {
 public:
  /// `study_dir` is the folder relative model paths are resolved against (the study file's
  /// folder). Throws std::invalid_argument naming the file and what is wrong (an unreadable
  /// or malformed URDF, a missing mesh, an unknown sole, a limit override of an unknown
  /// joint, a bad setting).
  ///
  /// `purpose`: a study prepared to be solved (the default) is refused while a leg joint's
  /// limit is a placeholder the study does not set (Study::unsettledLimits); one prepared to
  /// be edited (the app's document) is not, so that the user can set them, and lists what a
  /// solve waits for among its warnings() and in unsettledLimits().
  enum class Purpose { Solve, Edit };
  static std::unique_ptr<PreparedStudy> prepare(const Study& study, const std::string& study_dir,
                                                Purpose purpose = Purpose::Solve);
  /// loadStudyFile + prepare; messages name the study file. `extra_package_paths` (the
  /// CLI's --package-path, relative to the working folder) come after the study's own
  /// model.package_paths and are recorded, absolute, in study().
  static std::unique_ptr<PreparedStudy> loadFile(
      const std::string& study_path, const std::vector<std::string>& extra_package_paths = {},
      Purpose purpose = Purpose::Solve);

  const Study& study() const { return study_; }
  const std::string& urdfPath() const { return urdf_abs_; }  ///< absolute path of the URDF loaded
  /// The folders package:// meshes were looked for in, absolute, in order.
  const std::vector<std::string>& packagePaths() const { return package_paths_abs_; }
  /// The reduced model the gait uses (model/biped.hpp): the URDF with every joint but the
  /// legs' locked, and sole frames r_sole / l_sole.
  const Model& model() const { return *model_; }
  /// What the biped analysis found (legs, feet, locked joints, warnings).
  const BipedReport& biped() const { return *biped_; }
  /// The mirror check: whether the chain's bodies are the mirror average, and the largest
  /// asymmetry found (model/symmetry.hpp).
  const SymmetryReport& symmetry() const { return symmetry_; }
  /// What the user should know and the solve does not refuse: the biped analysis's warnings
  /// (placeholder limits, a side whose names disagree with the geometry) and the visual
  /// meshes that could not be read.
  const std::vector<std::string>& warnings() const { return warnings_; }
  /// The leg limits a solve still waits for (empty for a study prepared to be solved).
  const std::vector<LimitIssue>& unsettledLimits() const { return unsettled_; }
  const StanceChain& chain() const { return *chain_; }
  const JointLimitSet& limits() const { return limits_; }
  const GaitProblem& problem() const { return *problem_; }
  int parameterCount() const { return problem_->parametrization().parameterCount(); }

  /// Where the solver starts: `warm` if given, else the study's initial guess, else the
  /// default guess (defaultInitialGuess). Throws std::invalid_argument for a wrong size or a
  /// non-finite entry, naming where the vector came from (`warm_source`), and for a study
  /// initial guess with an entry outside the parameter box (defaultParameterBounds),
  /// naming it ("$.initial_guess[41]: 5 is outside the parameter box: …"). A warm start
  /// outside the box is not refused: the solver clamps it.
  Eigen::VectorXd startingPoint(const std::optional<Eigen::VectorXd>& warm = std::nullopt,
                                const std::string& warm_source = "warm start") const;

  /// The same study with another imposed speed (0 = free), sharing nothing mutable.
  std::unique_ptr<PreparedStudy> withImposedSpeed(double speed_mps) const;
  /// `study` prepared as this one's folder's (a design map's point): when its model block
  /// (URDF, stance sole, package paths, reduction) is this study's, the model and chain are
  /// shared and only the limits and the problem are posed anew; otherwise it is prepared
  /// from scratch. Throws as prepare does.
  std::unique_ptr<PreparedStudy> withStudy(const Study& study) const;

  PreparedStudy(const PreparedStudy&) = delete;
  PreparedStudy& operator=(const PreparedStudy&) = delete;

 private:
  PreparedStudy() = default;
  /// `study` with this one's model, chain and reports; its limits and problem posed anew.
  std::unique_ptr<PreparedStudy> sharingModel(const Study& study) const;
  Study study_;
  std::string study_dir_;
  std::string urdf_abs_;
  std::vector<std::string> package_paths_abs_;
  std::shared_ptr<const Model> model_;  // shared by withImposedSpeed copies
  std::shared_ptr<const BipedReport> biped_;
  SymmetryReport symmetry_;
  std::vector<std::string> warnings_;
  std::vector<LimitIssue> unsettled_;
  std::shared_ptr<const StanceChain> chain_;
  JointLimitSet limits_;
  std::unique_ptr<GaitProblem> problem_;
};

}  // namespace gs
