#include "run/prepared_study.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "model/mesh.hpp"
#include "model/symmetry.hpp"

namespace gs {

namespace fs = std::filesystem;

std::unique_ptr<PreparedStudy> PreparedStudy::prepare(const Study& study,
                                                      const std::string& study_dir,
                                                      Purpose purpose) {
  std::unique_ptr<PreparedStudy> p(new PreparedStudy());
  p->study_ = study;
  p->study_dir_ = study_dir;
  std::error_code ec;
  const fs::path urdf = fs::absolute(study.resolvedUrdf(study_dir), ec).lexically_normal();
  p->urdf_abs_ = ec ? study.resolvedUrdf(study_dir) : urdf.string();
  for (const std::string& d : study.resolvedPackagePaths(study_dir)) {
    const fs::path abs = fs::absolute(d, ec).lexically_normal();
    p->package_paths_abs_.push_back(ec ? d : abs.string());
  }
  const Model urdf_model = Model::loadUrdfFile(p->urdf_abs_, p->package_paths_abs_);
  Biped biped = analyseBiped(urdf_model, study.biped);
  // Placeholder or missing leg limits would bound the solve by nothing (or by zero).
  const std::vector<LimitIssue> unsettled = study.unsettledLimits(biped.report.limit_issues);
  if (!unsettled.empty() && purpose == Purpose::Solve)
    throw std::invalid_argument(unsettledLimitsMessage(unsettled));
  auto model = std::make_shared<const Model>(std::move(biped.model));
  // A placeholder limit the study sets is settled: no longer worth a warning.
  p->warnings_ = study.unsettledWarnings(biped.report);
  if (!unsettled.empty()) {
    p->unsettled_ = unsettled;
    p->warnings_.push_back("a solve is refused until they are set: " +
                           unsettledLimitsMessage(unsettled));
  }
  p->biped_ = std::make_shared<const BipedReport>(std::move(biped.report));
  // A missing or unreadable visual mesh is a warning (drawn as a box), never a refusal.
  (void)loadModelMeshes(*model, &p->warnings_);
  p->model_ = model;
  std::optional<StanceChain> raw;
  try {
    raw = StanceChain::build(*model, study.stance_sole);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("$.model.stance_sole: " + std::string(e.what()));
  }
  // The gait uses the mirror average of a nearly symmetric robot (CAD exports).
  try {
    p->chain_ = std::make_shared<const StanceChain>(symmetrise(*model, *raw, &p->symmetry_));
  } catch (const std::invalid_argument& e) {
    if (study.biped.payloads.empty()) throw;
    throw std::invalid_argument(std::string(e.what()) +
                                "; the study's payloads ($.model.payloads) are part of the "
                                "model: put one on the trunk at y = 0, or mirrored pairs on "
                                "the legs");
  }
  p->limits_ = study.limits(*p->chain_);
  p->problem_ = std::make_unique<GaitProblem>(*p->model_, *p->chain_, study.problem, p->limits_);
  return p;
}

std::unique_ptr<PreparedStudy> PreparedStudy::loadFile(
    const std::string& study_path, const std::vector<std::string>& extra_package_paths,
    Purpose purpose) {
  Study s = loadStudyFile(study_path);
  for (const std::string& d : extra_package_paths) {
    std::error_code ec;
    const fs::path abs = fs::absolute(d, ec);
    s.package_paths.push_back((ec ? fs::path(d) : abs).lexically_normal().string());
  }
  const std::string dir = fs::path(study_path).parent_path().string();
  try {
    return prepare(s, dir.empty() ? "." : dir, purpose);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(study_path + ": " + e.what());
  }
}

Eigen::VectorXd PreparedStudy::startingPoint(const std::optional<Eigen::VectorXd>& warm,
                                             const std::string& warm_source) const {
  const int np = parameterCount();
  auto check = [&](const Eigen::VectorXd& P, const std::string& source) {
    if (P.size() != np) {
      throw std::invalid_argument(
          source + ": " + std::to_string(P.size()) + " parameters, but this study has " +
          std::to_string(np) +
          " (12 (n - 1) + 12 + 7 with n = " + std::to_string(study_.problem.timing.segments) + ")");
    }
    for (int i = 0; i < np; ++i) {
      if (!std::isfinite(P[i]))
        throw std::invalid_argument(source + ": entry " + std::to_string(i) + " is not finite");
    }
    return P;
  };
  if (warm) return check(*warm, warm_source);
  if (study_.initial_guess) {
    Eigen::VectorXd P = check(
        Eigen::Map<const Eigen::VectorXd>(study_.initial_guess->data(),
                                          static_cast<Eigen::Index>(study_.initial_guess->size())),
        "$.initial_guess");
    // The study's own start must lie in the parameter box (docs/parameters.md): an entry
    // outside it is a mistake in the study (1e300 rad would make the first evaluation
    // overflow), refused naming the entry and what it is.
    const ParameterBounds b = defaultParameterBounds(*chain_, *problem_);
    const int n = study_.problem.timing.segments;
    static const char* kPose[7] = {"rear sole x, m",   "rear sole y, m", "rear sole yaw, rad",
                                   "pelvis x, m",      "pelvis y, m",    "pelvis z, m",
                                   "pelvis pitch, rad"};
    for (int i = 0; i < np; ++i) {
      if (P[i] >= b.lower[i] && P[i] <= b.upper[i]) continue;
      std::ostringstream m;
      m << "$.initial_guess[" << i << "]: " << P[i] << " is outside the parameter box: expected "
        << b.lower[i] << " to " << b.upper[i] << " (";
      if (i < 12 * (n - 1)) {
        m << "intermediate configuration " << i / 12 + 1 << ", joint '"
          << chain_->joints()[i % 12].name << "', rad";
      } else if (i < 12 * n) {
        m << "qd(T_s) of joint '" << chain_->joints()[i % 12].name << "', rad/s";
      } else {
        m << "double-support pose: " << kPose[i - 12 * n];
      }
      m << "; docs/parameters.md)";
      throw std::invalid_argument(m.str());
    }
    return P;
  }
  return defaultInitialGuess(*chain_, *problem_);
}

std::unique_ptr<PreparedStudy> PreparedStudy::sharingModel(const Study& study) const {
  std::unique_ptr<PreparedStudy> p(new PreparedStudy());
  p->study_ = study;
  p->study_dir_ = study_dir_;
  p->urdf_abs_ = urdf_abs_;
  p->package_paths_abs_ = package_paths_abs_;
  p->model_ = model_;
  p->biped_ = biped_;
  p->symmetry_ = symmetry_;
  p->warnings_ = warnings_;
  p->unsettled_ = unsettled_;
  p->chain_ = chain_;
  p->limits_ = study.limits(*p->chain_);
  p->problem_ =
      std::make_unique<GaitProblem>(*p->model_, *p->chain_, p->study_.problem, p->limits_);
  return p;
}

std::unique_ptr<PreparedStudy> PreparedStudy::withImposedSpeed(double speed_mps) const {
  Study s = study_;
  s.problem.imposed_speed_mps = speed_mps;
  return sharingModel(s);
}

std::unique_ptr<PreparedStudy> PreparedStudy::withStudy(const Study& study) const {
  using json = nlohmann::json;
  const bool same_model =
      json::parse(studyToJson(study))["model"] == json::parse(studyToJson(study_))["model"] &&
      study.package_paths == study_.package_paths;
  if (!same_model) return prepare(study, study_dir_);
  const std::vector<LimitIssue> unsettled = study.unsettledLimits(biped_->limit_issues);
  if (!unsettled.empty()) throw std::invalid_argument(unsettledLimitsMessage(unsettled));
  std::unique_ptr<PreparedStudy> p = sharingModel(study);
  // Its own overrides decide which placeholder limits are still worth a warning; the model's
  // other warnings (unreadable visual meshes) stay the base study's.
  p->unsettled_.clear();
  p->warnings_ = study.unsettledWarnings(*biped_);
  return p;
}

}  // namespace gs
