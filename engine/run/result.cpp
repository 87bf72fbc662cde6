#include "run/result.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "io/atomic_file.hpp"
#include "io/study.hpp"
#include "io/text_file.hpp"
#include "optim/limits.hpp"

namespace gs {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

/// JSON has no NaN: a value that is not finite is written as null.
json num(double x) {
  return std::isfinite(x) ? json(x + 0.0) : json(nullptr);
}

template <class V>
json arr(const V& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(num(v[i]));
  return a;
}

template <class V>
json rows(const std::vector<V>& vs) {
  json a = json::array();
  for (const V& v : vs) a.push_back(arr(v));
  return a;
}

const char* senseName(Sense s) {
  switch (s) {
    case Sense::AtMost: return "at_most";
    case Sense::AtLeast: return "at_least";
    default: return "equal";
  }
}

/// URDF rpy (R = Rz(yaw) Ry(pitch) Rx(roll)) of a rotation.
Eigen::Vector3d rpyOf(const Eigen::Matrix3d& R) {
  return {std::atan2(R(2, 1), R(2, 2)), std::atan2(-R(2, 0), std::hypot(R(2, 1), R(2, 2))),
          std::atan2(R(1, 0), R(0, 0))};
}

json vec3(const Eigen::Vector3d& v) {
  return json::array({num(v.x()), num(v.y()), num(v.z())});
}

/// What the gait used of the URDF, so that an independent tool can rebuild the reduced model
/// from the URDF alone: the locked joints' values, the soles, the symmetry, the joint classes.
void describeReduction(const PreparedStudy& prep, json& model) {
  const BipedReport& b = prep.biped();
  const StanceChain& chain = prep.chain();
  json locked = json::object();
  for (const LockedJoint& l : b.locked) {
    if (l.type == JointType::Floating || l.type == JointType::Planar)
      continue;  // the free base is dropped
    locked[l.name] = num(l.value);
  }
  model["locked_joints"] = locked;
  json classes = json::array();
  for (const ChainJoint& cj : chain.joints()) {
    std::string c = "unknown";
    for (const LegInfo& leg : b.legs) {
      for (size_t k = 0; k < leg.joints.size(); ++k) {
        if (leg.joints[k] == cj.name && k < leg.classes.size()) c = leg.classes[k];
      }
    }
    classes.push_back(c);
  }
  model["joint_classes"] = classes;
  const ContactSettings& contact = prep.study().problem.contact;
  auto sole = [&](const std::string& name) {
    const SoleInfo& si = b.soles[name == "l_sole" ? 1 : 0];
    // The sole the constraints used is the study's contact rectangle; the derived one, if
    // any, is beside it.
    json f{{"frame", name},
           {"link", si.frame_link},
           {"xyz", vec3(si.X_link_sole.p_AB)},
           {"rpy", vec3(rpyOf(si.X_link_sole.R_AB))},
           {"length_m", num(contact.sole_length_m)},
           {"width_m", num(contact.sole_width_m)},
           {"source", si.source}};
    if (si.length_m > 0) {
      f["derived_length_m"] = num(si.length_m);
      f["derived_width_m"] = num(si.width_m);
    }
    return f;
  };
  model["feet"] = {{"stance", sole(chain.stanceSole())}, {"swing", sole(chain.swingSole())}};
  const SymmetryReport& sym = prep.symmetry();
  model["symmetrised"] = sym.symmetrised;
  json largest = json::array();
  for (const Asymmetry& a : sym.largest) {
    largest.push_back({{"where", a.where},
                       {"quantity", a.quantity},
                       {"a", a.a},
                       {"b", a.b},
                       {"relative", num(a.relative)}});
  }
  model["largest_asymmetry"] = {{"summary", sym.summary()},
                                {"mass_relative", num(sym.largest_mass_relative)},
                                {"geometry_m", num(sym.largest_geometry_m)},
                                {"items", largest}};
}

/// A CSV field, quoted when it holds a separator or a quote (names come from the URDF).
std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

nlohmann::json energyJson(const GaitEnergy& e) {
  return {{"positive_work_J", num(e.positive_work_J)},
          {"negative_work_J", num(e.negative_work_J)},
          {"positive_work_per_m_J_per_m", num(e.positive_work_per_m_J_per_m)},
          {"mechanical_cost_of_transport", num(e.mechanical_cost_of_transport)},
          {"joule_loss_J", num(e.joule_loss_J)},
          {"electrical_energy_J", num(e.electrical_energy_J)},
          {"electrical_energy_per_m_J_per_m", num(e.electrical_energy_per_m_J_per_m)},
          {"cost_of_transport", num(e.cost_of_transport)},
          {"peak_electrical_power_W", num(e.peak_electrical_power_W)},
          {"mean_electrical_power_W", num(e.mean_electrical_power_W)}};
}

ResultSummary summarizeResult(const PreparedStudy& prep, const GaitEvaluation& ev) {
  ResultSummary s;
  const HalfStep& h = ev.step;
  const ContactSettings& c = prep.study().problem.contact;
  const double Ts = prep.study().problem.timing.step_duration_s;
  const double m = prep.chain().totalMass_kg(), g = -prep.chain().g_S_mps2().z();
  double fz_integral = 0.0;
  for (size_t k = 0; k + 1 < h.t_s.size(); ++k) {
    fz_integral += 0.5 * (ev.ground[k].force_S_N.z() + ev.ground[k + 1].force_S_N.z()) *
                   (h.t_s[k + 1] - h.t_s[k]);
  }
  s.mean_ground_force_z_N = fz_integral / Ts;
  s.weight_N = m * g;
  s.impulse_z_N_s = h.impact.impulse_S.z();
  s.vertical_momentum_balance = (fz_integral + s.impulse_z_N_s) / (m * g * Ts);
  s.min_cop_margin_m = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < ev.cop_S_m.size(); ++k) {
    const Eigen::Vector2d& p = ev.cop_S_m[k];  // the rectangle −L ≤ x ≤ 0, |y| ≤ l/2
    const double margin =
        std::min({-p.x(), p.x() + c.sole_length_m, c.sole_width_m / 2 - std::abs(p.y())});
    s.min_cop_margin_m =
        std::min(s.min_cop_margin_m,
                 std::isfinite(margin) ? margin : -std::numeric_limits<double>::infinity());
    s.max_abs_torque_Nm = std::max(s.max_abs_torque_Nm, ev.torque_Nm[k].cwiseAbs().maxCoeff());
    s.max_abs_joint_rate_radps =
        std::max(s.max_abs_joint_rate_radps, h.qd_radps[k].cwiseAbs().maxCoeff());
  }
  s.energy =
      gaitEnergy(h.t_s, ev.torque_Nm, h.qd_radps, prep.limits(), h.half_step_length_m, s.weight_N);
  return s;
}

namespace {
/// solution.limits: what limits the gait (optim/limits.hpp), most severe first.
json limitsToJson(const PreparedStudy& prep, const SolveResult& r) {
  json out = json::array();
  for (const LimitingGroup& g : limitsOfSolve(prep, r)) {
    out.push_back({{"family", g.family},
                   {"label", g.label},
                   {"subject", g.subject},
                   {"unit", g.unit},
                   {"sense", senseName(g.sense)},
                   {"margin", num(g.margin)},
                   {"value", num(g.value)},
                   {"bound", num(g.bound)},
                   {"time_s", num(g.time_s)},
                   {"rows_binding", g.rows_binding},
                   {"rows_violated", g.rows_violated},
                   {"samples", g.samples},
                   {"constraint", g.constraint},
                   {"cost_drop_percent", num(g.cost_drop_percent)},
                   {"relax_step", num(g.relax_step)},
                   {"text", describeLimit(g)}});
  }
  return out;
}
}  // namespace

std::vector<LimitingGroup> limitsOfSolve(const PreparedStudy& prep, const SolveResult& r) {
  const double tol = prep.study().solver.feasibility_tolerance;
  // Sensitivities only at an optimum: elsewhere the multipliers mean nothing.
  // And only with this problem's rows (the same families, names, bounds and senses): a result
  // of a problem with other rows (another imposed speed, a list of families of one's own)
  // gets none. Settings that change values but no bound (μ, masses) are not told apart.
  const ConstraintLayout& mine = prep.problem().constraintLayout();
  const bool same_rows =
      r.evaluation.layout &&
      (r.evaluation.layout.get() == &mine ||
       std::equal(mine.begin(), mine.end(), r.evaluation.layout->begin(),
                  r.evaluation.layout->end(), [](const ConstraintInfo& a, const ConstraintInfo& b) {
                    return a.family == b.family && a.name == b.name && a.bound == b.bound &&
                           a.sense == b.sense;
                  }));
  Eigen::VectorXd lambda;
  if (r.status == SolveStatus::Converged && same_rows)
    lambda = boundMultipliers(prep.chain(), prep.problem(), r.P, tol);
  return limitingConstraints(r.evaluation, tol, prep.problem().families(),
                             lambda.size() ? &lambda : nullptr);
}

namespace {

/// result.json's "solution" block, and its constraints[] array (kept apart: the map file
/// takes the block without it).
json solutionBlock(const PreparedStudy& prep, const SolveResult& r, json* constraints_out) {
  const GaitEvaluation& ev = r.evaluation;
  const HalfStep& h = ev.step;
  const double Ts = prep.study().problem.timing.step_duration_s;
  const double tol = prep.study().solver.feasibility_tolerance;
  json active = json::array();
  json constraints = json::array();
  for (const Constraint& c : ev.constraints) {
    const double m = c.margin();
    if (m <= tol) active.push_back(c.name);
    if (constraints_out != nullptr)
      constraints.push_back({{"name", c.name},
                             {"family", c.family},
                             {"sense", senseName(c.sense)},
                             {"value", num(c.value)},
                             {"bound", num(c.bound)},
                             {"margin", num(m)}});
  }
  if (constraints_out != nullptr) *constraints_out = std::move(constraints);
  return {{"status", toString(r.status)},
          {"message", r.message},
          {"cost_J", num(ev.cost_J)},
          {"torque_integral_N2m2s", num(ev.torque_integral_N2m2s)},
          {"half_step_length_m", num(h.half_step_length_m)},
          {"speed_mps", num(h.half_step_length_m / Ts)},
          {"iterations", r.iterations},
          {"evaluations", r.evaluations},
          {"restarts", r.restarts},
          {"solver", toString(r.algorithm)},
          {"wall_time_s", r.wall_time_s},
          {"max_constraint_violation", num(ev.maxViolation())},
          {"parameters", arr(r.P)},
          {"active_constraints", active},
          {"limits", limitsToJson(prep, r)}};
}

}  // namespace

std::string resultSolutionJson(const PreparedStudy& prep, const SolveResult& r) {
  return solutionBlock(prep, r, nullptr).dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string resultToJson(const PreparedStudy& prep, const SolveResult& r) {
  const StanceChain& chain = prep.chain();
  const GaitEvaluation& ev = r.evaluation;
  const HalfStep& h = ev.step;
  json j;
  j["format"] = "gaitstudio.result";
  j["version"] = 1;
  json joints = json::array();
  for (const ChainJoint& cj : chain.joints()) joints.push_back(cj.name);
  j["model"] = {{"urdf", prep.urdfPath()},
                {"name", prep.model().name()},
                {"total_mass_kg", chain.totalMass_kg()},
                {"gravity_mps2", -chain.g_S_mps2().z()},
                {"stance_sole", chain.stanceSole()},
                {"swing_sole", chain.swingSole()},
                {"joints", joints},
                {"package_paths", prep.packagePaths()}};
  describeReduction(prep, j["model"]);
  j["study"] = json::parse(studyToJson(prep.study()));
  // The payloads in the model block too (only when there are some: other files unchanged),
  // as the locked postures are: with them the model the gait used is rebuilt from the URDF.
  if (!prep.study().biped.payloads.empty()) {
    j["model"]["payloads"] = j["study"]["model"]["payloads"];
    j["model"]["payload_mass_kg"] = prep.biped().payload_mass_kg;
  }

  json constraints;
  j["solution"] = solutionBlock(prep, r, &constraints);

  std::vector<Eigen::Vector3d> force, moment;
  for (const GroundWrench& w : ev.ground) {
    force.push_back(w.force_S_N);
    moment.push_back(w.moment_S_Nm);
  }
  j["samples"] = {{"t_s", h.t_s},
                  {"q_rad", rows(h.q_rad)},
                  {"qd_radps", rows(h.qd_radps)},
                  {"qdd_radps2", rows(h.qdd_radps2)},
                  {"torque_Nm", rows(ev.torque_Nm)},
                  {"ground_force_N", rows(force)},
                  {"ground_moment_Nm", rows(moment)},
                  {"cop_m", rows(ev.cop_S_m)}};

  const Vector12d qd_plus = h.impact.V_plus.tail<12>();
  const Vector12d qd_next = prep.problem().parametrization().legExchange().E() * qd_plus;
  j["impact"] = {{"qd_minus_radps", arr(h.qdT)},
                 {"qd_plus_radps", arr(qd_plus)},
                 {"qd_plus_exchanged_radps", arr(qd_next)},
                 {"stance_foot_twist_plus", arr(h.impact.V_plus.head<6>())},
                 {"impulse_N_s", arr(h.impact.impulse_S.head<3>())},
                 {"impulse_moment_N_m_s", arr(h.impact.impulse_S.tail<3>())}};
  const ResultSummary sum = summarizeResult(prep, ev);
  j["summary"] = {{"mean_ground_force_z_N", num(sum.mean_ground_force_z_N)},
                  {"weight_N", num(sum.weight_N)},
                  {"impulse_z_N_s", num(sum.impulse_z_N_s)},
                  {"vertical_momentum_balance", num(sum.vertical_momentum_balance)},
                  {"min_cop_margin_m", num(sum.min_cop_margin_m)},
                  {"max_abs_torque_Nm", num(sum.max_abs_torque_Nm)},
                  {"max_abs_joint_rate_radps", num(sum.max_abs_joint_rate_radps)},
                  {"energy", energyJson(sum.energy)}};
  j["constraints"] = constraints;
  // Names come from files: replace invalid UTF-8 rather than fail on it.
  return j.dump(1, ' ', false, json::error_handler_t::replace) + "\n";
}

std::string csvNumber(double x, int significant) {
  if (!std::isfinite(x)) return "";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", significant, x + 0.0);
  return buf;
}

std::string samplesToCsv(const PreparedStudy& prep, const SolveResult& r) {
  const GaitEvaluation& ev = r.evaluation;
  const HalfStep& h = ev.step;
  std::ostringstream out;
  out << "t_s";
  const char* kinds[4][2] = {
      {"q_", "_rad"}, {"qd_", "_radps"}, {"qdd_", "_radps2"}, {"torque_", "_Nm"}};
  for (const auto& k : kinds) {
    for (const ChainJoint& cj : prep.chain().joints())
      out << ',' << csvField(k[0] + cj.name + k[1]);
  }
  out << ",ground_force_x_N,ground_force_y_N,ground_force_z_N"
         ",ground_moment_x_Nm,ground_moment_y_Nm,ground_moment_z_Nm,cop_x_m,cop_y_m\n";
  for (size_t s = 0; s < h.t_s.size(); ++s) {
    out << csvNumber(h.t_s[s]);
    for (const Vector12d* v : {&h.q_rad[s], &h.qd_radps[s], &h.qdd_radps2[s], &ev.torque_Nm[s]}) {
      for (int i = 0; i < 12; ++i) out << ',' << csvNumber((*v)[i]);
    }
    for (int i = 0; i < 3; ++i) out << ',' << csvNumber(ev.ground[s].force_S_N[i]);
    for (int i = 0; i < 3; ++i) out << ',' << csvNumber(ev.ground[s].moment_S_Nm[i]);
    out << ',' << csvNumber(ev.cop_S_m[s].x()) << ',' << csvNumber(ev.cop_S_m[s].y()) << '\n';
  }
  return out.str();
}

void writeResultFiles(const PreparedStudy& prep, const SolveResult& r, const std::string& dir) {
  // Build both texts before touching the disk: a failure here writes nothing.
  const std::string result = resultToJson(prep, r);
  const std::string samples = samplesToCsv(prep, r);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw std::runtime_error(dir + ": cannot create the output folder" +
                             (ec ? " (" + ec.message() + ")" : ""));
  }
  writeFilesAtomically({{(fs::path(dir) / "result.json").string(), result},
                        {(fs::path(dir) / "samples.csv").string(), samples}});
}

namespace {

json parseResultJson(const std::string& text, const std::string& path) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number like 1e400
    throw std::invalid_argument(path + ": not valid JSON (" + e.what() + ")");
  }
}

/// What a warm start needs, from a parsed result file.
ResultParameters parametersOf(const json& j, const std::string& path) {
  auto fail = [&](const std::string& key, const std::string& what) {
    throw std::invalid_argument(path + ": " + key + ": " + what);
  };
  if (!j.is_object() || j.value("format", json()) != "gaitstudio.result")
    fail("$.format", "expected \"gaitstudio.result\"");
  if (j.value("version", json()) != 1) fail("$.version", "expected 1");
  ResultParameters out;
  const json* params = nullptr;
  if (j.contains("solution") && j["solution"].is_object() && j["solution"].contains("parameters")) {
    params = &j["solution"]["parameters"];
  }
  if (params == nullptr || !params->is_array())
    fail("$.solution.parameters", "missing (an array of numbers)");
  out.parameters.resize(static_cast<Eigen::Index>(params->size()));
  for (size_t i = 0; i < params->size(); ++i) {
    const json& v = (*params)[i];
    if (!v.is_number() || !std::isfinite(v.get<double>())) {
      fail("$.solution.parameters[" + std::to_string(i) + "]", "not a finite number");
    }
    out.parameters[static_cast<Eigen::Index>(i)] = v.get<double>();
  }
  const json model = j.value("model", json::object());
  if (!model.contains("joints") || !model["joints"].is_array())
    fail("$.model.joints", "missing (an array of names)");
  for (const json& n : model["joints"]) {
    if (!n.is_string()) fail("$.model.joints", "expected joint names");
    out.joints.push_back(n.get<std::string>());
  }
  if (!model.contains("stance_sole") || !model["stance_sole"].is_string())
    fail("$.model.stance_sole", "missing");
  out.stance_sole = model["stance_sole"].get<std::string>();
  // Read as a double first: json's get<int>() of 1e300 or 2^40 is an out-of-range cast.
  const json* segments = nullptr;
  if (j.contains("study") && j["study"].is_object() && j["study"].contains("timing") &&
      j["study"]["timing"].is_object() && j["study"]["timing"].contains("segments")) {
    segments = &j["study"]["timing"]["segments"];
  }
  if (segments == nullptr || !segments->is_number())
    fail("$.study.timing.segments", "missing (an integer)");
  const double n = segments->get<double>();
  if (std::floor(n) != n || n < 1 || n > std::numeric_limits<int>::max()) {
    std::ostringstream shown;
    shown << n;
    fail("$.study.timing.segments", shown.str() + " is not a positive integer");
  }
  out.segments = static_cast<int>(n);
  return out;
}

}  // namespace

ResultParameters readResultParameters(const std::string& path) {
  return parseResultParameters(readTextFile(path, 256, "result"), path);
}

ResultParameters parseResultParameters(const std::string& text, const std::string& path) {
  return parametersOf(parseResultJson(text, path), path);
}

Eigen::VectorXd warmStartFromResult(const PreparedStudy& prep, const std::string& path) {
  return warmStartFromParameters(prep, readResultParameters(path), path);
}

Eigen::VectorXd warmStartFromParameters(const PreparedStudy& prep, const ResultParameters& r,
                                        const std::string& path) {
  std::vector<std::string> names;
  for (const ChainJoint& cj : prep.chain().joints()) names.push_back(cj.name);
  if (r.joints != names)
    throw std::invalid_argument(path + ": $.model.joints: not this study's chain");
  if (r.stance_sole != prep.chain().stanceSole()) {
    throw std::invalid_argument(path + ": $.model.stance_sole: '" + r.stance_sole +
                                "', the study stands on '" + prep.chain().stanceSole() + "'");
  }
  if (r.segments != prep.study().problem.timing.segments) {
    throw std::invalid_argument(path + ": $.study.timing.segments: " + std::to_string(r.segments) +
                                ", the study has " +
                                std::to_string(prep.study().problem.timing.segments));
  }
  return prep.startingPoint(r.parameters, path + ": $.solution.parameters");
}

namespace {

OpenedResult readOpenedResult(const std::string& path) {
  const json j = parseResultJson(readTextFile(path, 256, "result"), path);
  const ResultParameters params = parametersOf(j, path);
  auto fail = [&](const std::string& key, const std::string& what) {
    throw std::invalid_argument(path + ": " + key + ": " + what);
  };
  if (!j.contains("study") || !j["study"].is_object())
    fail("$.study", "missing (the study solved)");
  const json& model = j["model"];
  if (!model.contains("urdf") || !model["urdf"].is_string() ||
      model["urdf"].get<std::string>().empty())
    fail("$.model.urdf", "missing (the URDF solved)");
  const json& sol = j["solution"];
  const std::string status_text = sol.value("status", std::string());
  std::optional<SolveStatus> status;
  for (SolveStatus st :
       {SolveStatus::Converged, SolveStatus::Infeasible, SolveStatus::IterationLimit,
        SolveStatus::Cancelled, SolveStatus::Failed}) {
    if (status_text == toString(st)) status = st;
  }
  if (!status) fail("$.solution.status", "'" + status_text + "' is not a solve status");
  // The study as solved: its model is the file's (absolute) URDF and package folders.
  Study study = parseStudy(j["study"].dump(), path + " ($.study)");
  study.urdf_path = model["urdf"].get<std::string>();
  // The folders its meshes were found in, as resolved when it was solved (older files: the
  // study's own, relative to the result's folder).
  if (model.contains("package_paths") && model["package_paths"].is_array()) {
    study.package_paths.clear();
    for (const json& d : model["package_paths"]) {
      if (!d.is_string()) fail("$.model.package_paths", "expected folder names");
      study.package_paths.push_back(d.get<std::string>());
    }
  }
  const std::string dir =
      fs::path(path).has_parent_path() ? fs::path(path).parent_path().string() : std::string(".");
  OpenedResult out;
  try {
    out.prepared = PreparedStudy::prepare(study, dir, PreparedStudy::Purpose::Edit);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": its study cannot be prepared: " + e.what());
  }
  SolveResult& r = out.result;
  r.P = warmStartFromParameters(*out.prepared, params, path);
  ChainData data;
  try {
    r.evaluation = out.prepared->problem().evaluate(r.P, data);
  } catch (const std::exception& e) {
    throw std::invalid_argument(
        path + ": $.solution.parameters: cannot be evaluated: " + std::string(e.what()));
  }
  r.status = *status;
  auto integer = [&](const char* key) {
    const json v = sol.value(key, json());
    return v.is_number_integer() ? static_cast<int>(v.get<long long>()) : 0;
  };
  r.message = sol.value("message", std::string());
  r.iterations = integer("iterations");
  r.evaluations = integer("evaluations");
  r.restarts = integer("restarts");
  // Files written before the key existed were solved by NLopt's SLSQP, the default then.
  const json solver = sol.value("solver", json());
  r.algorithm =
      solver.is_string()
          ? solverAlgorithmFromString(solver.get<std::string>()).value_or(SolverAlgorithm::Slsqp)
          : SolverAlgorithm::Slsqp;
  const json wall = sol.value("wall_time_s", json());
  r.wall_time_s = wall.is_number() ? wall.get<double>() : 0.0;
  return out;
}

}  // namespace

OpenedResult openResultFile(const std::string& path) {
  try {
    return readOpenedResult(path);
  } catch (const json::exception& e) {  // a key of the wrong type
    throw std::invalid_argument(path + ": a value of the wrong type (" + e.what() + ")");
  }
}

}  // namespace gs
