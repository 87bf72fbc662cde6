#include "io/study.hpp"

#include "io/atomic_file.hpp"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace gs {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

constexpr std::uintmax_t kMaxStudyBytes = 4u << 20;

/// Reads one JSON object strictly: every key read is ticked off, finish() refuses the rest.
class ObjectReader {
 public:
  ObjectReader(const json& j, std::string path, const std::string& source)
      : j_(j), path_(std::move(path)), source_(source) {
    if (!j_.is_object()) fail(path_, "expected an object");
  }
  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw std::invalid_argument(source_ + ": " + path + ": " + what);
  }
  std::string key(const char* k) const { return path_ + "." + k; }
  bool has(const char* k) {
    seen_.insert(k);
    return j_.contains(k) && !j_.at(k).is_null();
  }
  /// A required member (model): missing or null is refused with its key path.
  const json& at(const char* k) {
    seen_.insert(k);
    if (!j_.contains(k) || j_.at(k).is_null()) fail(key(k), "missing (an object is required)");
    return j_.at(k);
  }
  /// A number in [lo, hi] (or (lo, hi] when lo_open); `def` if absent, error if required.
  double number(const char* k, std::optional<double> def, double lo, double hi,
                bool lo_open = false) {
    if (!has(k)) {
      if (def) return *def;
      fail(key(k), "missing (a number is required)");
    }
    const json& v = j_.at(k);
    if (!v.is_number()) fail(key(k), std::string("expected a number, found ") + v.type_name());
    const double x = v.get<double>();
    if (!std::isfinite(x) || (lo_open ? !(x > lo) : !(x >= lo)) || !(x <= hi)) {
      std::ostringstream m;
      m << x << " is out of range: expected " << (lo_open ? "> " : ">= ") << lo << " and <= " << hi;
      fail(key(k), m.str());
    }
    return x;
  }
  /// An integer in [lo, hi]; `def` if absent. A number with an integral value written as a
  /// float (50.0, 1e2) counts as that integer; 3.5 does not.
  int integer(const char* k, int def, int lo, int hi) {
    if (!has(k)) return def;
    const json& v = j_.at(k);
    if (!v.is_number()) fail(key(k), std::string("expected an integer, found ") + v.type_name());
    auto outOfRange = [&](const std::string& shown) {
      fail(key(k), shown + " is out of range: expected " + std::to_string(lo) + " to " +
                       std::to_string(hi));
    };
    if (v.is_number_unsigned()) {  // may exceed the signed range (2^63 and above)
      const auto x = v.get<std::uint64_t>();
      if (x > static_cast<std::uint64_t>(hi) || static_cast<long long>(x) < lo)
        outOfRange(std::to_string(x));
      return static_cast<int>(x);
    }
    if (v.is_number_integer()) {
      const auto x = v.get<std::int64_t>();
      if (x < lo || x > hi) outOfRange(std::to_string(x));
      return static_cast<int>(x);
    }
    const double x = v.get<double>();
    if (std::floor(x) != x) {
      std::ostringstream m;
      m << "expected an integer, found " << x;
      fail(key(k), m.str());
    }
    if (x < lo || x > hi) {
      std::ostringstream m;
      m << x;
      outOfRange(m.str());
    }
    return static_cast<int>(x);
  }
  std::string string(const char* k, const std::optional<std::string>& def) {
    if (!has(k)) {
      if (def) return *def;
      fail(key(k), "missing (a string is required)");
    }
    const json& v = j_.at(k);
    if (!v.is_string()) fail(key(k), std::string("expected a string, found ") + v.type_name());
    return v.get<std::string>();
  }
  /// Three finite numbers within ±1000 ([x, y, z]); zero if absent.
  Eigen::Vector3d vector3(const char* k) {
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    if (!has(k)) return v;
    const json& a = j_.at(k);
    if (!a.is_array() || a.size() != 3) fail(key(k), "expected an array of 3 numbers");
    for (int i = 0; i < 3; ++i) {
      if (!a[i].is_number() || !std::isfinite(a[i].get<double>()) ||
          std::abs(a[i].get<double>()) > 1e3) {
        fail(key(k) + "[" + std::to_string(i) + "]", "expected a finite number within ±1000");
      }
      v[i] = a[i].get<double>();
    }
    return v;
  }
  void finish() const {
    for (const auto& [k, v] : j_.items()) {
      if (!seen_.count(k)) fail(path_ + "." + k, "unknown key");
    }
  }

 private:
  const json& j_;
  std::string path_;
  const std::string& source_;
  std::set<std::string> seen_;
};

/// Where a JSON parser stands, as a key path: the parser's callback reports every key and
/// every finished value, so when it stops on bad text the path names the value it was
/// reading ("$.timing.step_duration_s" for `"step_duration_s": NaN`).
class JsonPathTracker {
 public:
  bool operator()(int /*depth*/, json::parse_event_t event, const json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start: frames_.push_back({false, std::nullopt, 0}); break;
      case json::parse_event_t::array_start: frames_.push_back({true, std::nullopt, 0}); break;
      case json::parse_event_t::key:
        if (!frames_.empty() && parsed.is_string()) frames_.back().key = parsed.get<std::string>();
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!frames_.empty()) frames_.pop_back();
        finishedValue();
        break;
      case json::parse_event_t::value: finishedValue(); break;
    }
    return true;
  }
  std::string path() const {
    std::string p = "$";
    for (const Frame& f : frames_) {
      if (f.array)
        p += "[" + std::to_string(f.count) + "]";
      else if (f.key)
        p += "." + *f.key;
    }
    return p;
  }

 private:
  struct Frame {
    bool array;
    std::optional<std::string> key;  // object: the member being read
    long count;                      // array: elements finished (the index of the one being read)
  };
  void finishedValue() {
    if (frames_.empty()) return;
    if (frames_.back().array)
      ++frames_.back().count;
    else
      frames_.back().key.reset();
  }
  std::vector<Frame> frames_;
};

/// json::parse, with every failure an std::invalid_argument naming `source` and the key path
/// it happened at. JSON has no NaN or infinity, and a number beyond ±1.8e308 does not fit a
/// double: both are refused here, where the text is.
json parseJson(const std::string& text, const std::string& source) {
  JsonPathTracker where;
  const json::parser_callback_t cb = [&where](int depth, json::parse_event_t event, json& parsed) {
    return where(depth, event, parsed);
  };
  try {
    return json::parse(text, cb);
  } catch (const json::parse_error& e) {
    std::string hint;
    const size_t at = e.byte > 0 ? e.byte - 1 : 0;
    if (at < text.size()) {
      const std::string tail = text.substr(at > 0 && text[at - 1] == '-' ? at - 1 : at, 9);
      for (const char* word : {"NaN", "nan", "Infinity", "-Infinity", "inf", "-inf"}) {
        if (tail.rfind(word, 0) == 0)
          hint = " (JSON has no NaN or infinity: every number must be finite)";
      }
    }
    throw std::invalid_argument(source + ": " + where.path() + ": not valid JSON: " + e.what() +
                                hint);
  } catch (const json::exception& e) {  // out_of_range.406: a number too large for a double (1e999)
    throw std::invalid_argument(source + ": " + where.path() + ": not valid JSON: " + e.what() +
                                " (a number must be finite, within ±1.8e308)");
  }
}

}  // namespace

std::string Study::resolvedUrdf(const std::string& study_dir) const {
  fs::path p(urdf_path);
  if (p.is_relative()) p = fs::path(study_dir) / p;
  return p.lexically_normal().string();
}

std::vector<std::string> Study::resolvedPackagePaths(const std::string& study_dir) const {
  std::vector<std::string> out;
  for (const std::string& d : package_paths) {
    fs::path p(d);
    if (p.is_relative()) p = fs::path(study_dir) / p;
    out.push_back(p.lexically_normal().string());
  }
  return out;
}

JointLimitSet Study::limits(const StanceChain& chain) const {
  JointLimitSet l = JointLimitSet::fromChain(chain);
  for (const auto& [name, o] : joints) {
    int i = 0;
    while (i < kChainJoints && chain.joints()[i].name != name) ++i;
    if (i == kChainJoints) {
      throw std::invalid_argument("$.joints." + name +
                                  ": no joint of that name on the sole-to-sole chain");
    }
    if (o.lower_rad) l.lower_rad[i] = *o.lower_rad;
    if (o.upper_rad) l.upper_rad[i] = *o.upper_rad;
    if (o.velocity_radps) l.velocity_radps[i] = *o.velocity_radps;
    if (o.effort_Nm) l.effort_Nm[i] = *o.effort_Nm;
    if (o.stall_torque_Nm) l.stall_torque_Nm[i] = *o.stall_torque_Nm;
    if (o.no_load_speed_radps) l.no_load_speed_radps[i] = *o.no_load_speed_radps;
    if (o.torque_constant_NmpA) {
      l.gear_ratio[i] = o.gear_ratio.value_or(1.0);
      l.torque_constant_NmpA[i] = *o.torque_constant_NmpA;
      l.winding_resistance_ohm[i] = *o.winding_resistance_ohm;
    }
    if (!(l.lower_rad[i] <= l.upper_rad[i])) {
      throw std::invalid_argument("$.joints." + name + ": lower_rad " +
                                  std::to_string(l.lower_rad[i]) + " is above upper_rad " +
                                  std::to_string(l.upper_rad[i]));
    }
  }
  // The half step mirrors one step onto the next: chain joint i is the stance leg's in one
  // half step and the other leg's (chain joint 11 − i, its mirror) in the next, so an
  // actuator on one side only would bound or cost the wrong joint half of the time.
  for (int i = 0; i < kChainJoints / 2; ++i) {
    const int m = kChainJoints - 1 - i;
    struct Field {
      const char* name;
      const Vector12d& v;
    };
    for (const Field& f :
         {Field{"stall_torque_Nm", l.stall_torque_Nm},
          Field{"no_load_speed_radps", l.no_load_speed_radps}, Field{"gear_ratio", l.gear_ratio},
          Field{"torque_constant_NmpA", l.torque_constant_NmpA},
          Field{"winding_resistance_ohm", l.winding_resistance_ohm}}) {
      if (f.v[i] == f.v[m]) continue;
      const std::string& a = chain.joints()[static_cast<size_t>(i)].name;
      const std::string& b = chain.joints()[static_cast<size_t>(m)].name;
      auto shown = [](double x) {
        std::ostringstream s;
        s << x;
        return x > 0 ? s.str() : std::string("none");
      };
      throw std::invalid_argument(
          "$.joints." + a + "." + f.name + ": " + shown(f.v[i]) + ", and its mirror '" + b +
          "' has " + shown(f.v[m]) +
          ": the half-step gait mirrors one step onto the next, so both legs need the same "
          "actuators (set both joints, or joints.* in a map)");
    }
  }
  return l;
}

std::vector<LimitIssue> Study::unsettledLimits(const std::vector<LimitIssue>& issues) const {
  std::vector<LimitIssue> out;
  for (const LimitIssue& i : issues) {
    const auto o = joints.find(i.joint);
    bool settled = false;
    if (o != joints.end()) {
      if (i.field == "range")
        settled = o->second.lower_rad && o->second.upper_rad;
      else if (i.field == "velocity_radps")
        settled = o->second.velocity_radps.has_value();
      else if (i.field == "effort_Nm")
        settled = o->second.effort_Nm.has_value();
    }
    if (!settled) out.push_back(i);
  }
  return out;
}

std::vector<std::string> Study::unsettledWarnings(const BipedReport& report) const {
  std::vector<std::string> out;
  for (const std::string& w : report.warnings) {
    bool settled = false;
    for (const LimitIssue& i : report.limit_issues) {
      settled =
          settled || (w == "joint '" + i.joint + "': " + i.what && unsettledLimits({i}).empty());
    }
    if (!settled) out.push_back(w);
  }
  return out;
}

std::string unsettledLimitsMessage(const std::vector<LimitIssue>& unsettled) {
  std::string m =
      "the solve bounds each leg joint's torque, speed and range by its limits, and the URDF "
      "leaves " +
      std::string(unsettled.size() == 1 ? "one" : std::to_string(unsettled.size())) +
      " of them out or as a placeholder; set " + (unsettled.size() == 1 ? "it" : "them") +
      " in the study's \"joints\" section: ";
  for (size_t k = 0; k < unsettled.size(); ++k) {
    const LimitIssue& i = unsettled[k];
    const std::string key = i.field == "range" ? "lower_rad and .upper_rad" : i.field;
    m += (k ? "; '" : "'") + i.joint + "' (" + i.what + ": set $.joints." + i.joint + "." + key +
         ")";
  }
  return m;
}

Study parseStudy(const std::string& text, const std::string& source) {
  const json j = parseJson(text, source);
  Study s;
  ObjectReader root(j, "$", source);
  if (root.string("format", std::nullopt) != "gaitstudio.study") {
    root.fail("$.format", "expected \"gaitstudio.study\"");
  }
  if (root.integer("version", 0, 0, 1000) != 1) root.fail("$.version", "only version 1 is known");
  {
    ObjectReader m(root.at("model"), "$.model", source);
    s.urdf_path = m.string("urdf", std::nullopt);
    if (s.urdf_path.empty()) m.fail("$.model.urdf", "empty path");
    s.stance_sole = m.string("stance_sole", std::string("r_sole"));
    if (s.stance_sole != "r_sole" && s.stance_sole != "l_sole") {
      m.fail("$.model.stance_sole", "'" + s.stance_sole + "': expected \"r_sole\" or \"l_sole\"");
    }
    if (m.has("package_paths")) {
      const json& pp = m.at("package_paths");
      if (!pp.is_array()) m.fail("$.model.package_paths", "expected an array of folder paths");
      for (size_t i = 0; i < pp.size(); ++i) {
        if (!pp[i].is_string() || pp[i].get<std::string>().empty()) {
          m.fail("$.model.package_paths[" + std::to_string(i) + "]",
                 "expected a folder path (a non-empty string)");
        }
        s.package_paths.push_back(pp[i].get<std::string>());
      }
    }
    if (m.has("locked_joints")) {
      const json& lj = m.at("locked_joints");
      if (!lj.is_object())
        m.fail("$.model.locked_joints", "expected an object: joint name -> position in rad or m");
      for (const auto& [name, v] : lj.items()) {
        if (!v.is_number())
          m.fail("$.model.locked_joints." + name,
                 std::string("expected a number (rad or m), found ") + v.type_name());
        const double x = v.get<double>();
        if (!std::isfinite(x) || std::abs(x) > 1e3)
          m.fail("$.model.locked_joints." + name, "expected a finite position within ±1000");
        s.biped.locked_joints[name] = x;
      }
    }
    if (m.has("feet")) {
      ObjectReader f(m.at("feet"), "$.model.feet", source);
      for (const char* side : {"right", "left"}) {
        if (!f.has(side)) continue;
        const std::string path = std::string("$.model.feet.") + side;
        ObjectReader o(f.at(side), path, source);
        SoleOverride so;
        so.link = o.string("link", std::nullopt);
        if (so.link.empty()) o.fail(path + ".link", "empty link name");
        so.xyz_m = o.vector3("xyz");
        so.rpy_rad = o.vector3("rpy");
        so.length_m = o.number("length_m", 0.0, 0.0, 10.0);
        so.width_m = o.number("width_m", 0.0, 0.0, 10.0);
        o.finish();
        (std::string(side) == "right" ? s.biped.right_sole : s.biped.left_sole) = so;
      }
      f.finish();
    }
    if (m.has("payloads")) {
      const json& pl = m.at("payloads");
      if (!pl.is_object())
        m.fail("$.model.payloads",
               "expected an object: payload name -> {\"link\", \"mass_kg\", \"xyz_m\"}");
      for (const auto& [name, v] : pl.items()) {
        const std::string path = "$.model.payloads." + name;
        if (name.empty() || name.find('.') != std::string::npos)
          m.fail(path, "a payload's name must be non-empty and hold no '.'");
        ObjectReader o(v, path, source);
        Payload p;
        p.link = o.string("link", std::nullopt);
        if (p.link.empty()) o.fail(path + ".link", "empty link name");
        p.mass_kg = o.number("mass_kg", std::nullopt, 0.0, 1000.0);
        p.p_link_m = o.vector3("xyz_m");
        o.finish();
        s.biped.payloads[name] = p;
      }
    }
    m.finish();
  }
  GaitProblemSettings& p = s.problem;
  if (root.has("timing")) {
    ObjectReader t(root.at("timing"), "$.timing", source);
    p.timing.step_duration_s = t.number("step_duration_s", p.timing.step_duration_s,
                                        kMinStepDuration_s, kMaxStepDuration_s);
    p.timing.segments = t.integer("segments", p.timing.segments, 1, kMaxSegments);
    p.timing.samples = t.integer("samples", p.timing.samples, 2, kMaxSamples);
    t.finish();
  }
  // Limits of the timing together (samples x parameters), as GaitProblem checks them.
  if (const std::string e = gaitTimingLimitError(p.timing); !e.empty()) {
    root.fail("$." + e.substr(0, e.find(':')), e.substr(e.find(':') + 2));
  }
  if (root.has("speed")) {
    ObjectReader v(root.at("speed"), "$.speed", source);
    p.imposed_speed_mps =
        v.has("imposed_mps") ? v.number("imposed_mps", std::nullopt, 0.0, 100.0, true) : 0.0;
    v.finish();
  }
  if (root.has("contact")) {
    ObjectReader c(root.at("contact"), "$.contact", source);
    p.contact.friction_coefficient =
        c.number("friction_coefficient", p.contact.friction_coefficient, 0.0, 10.0, true);
    p.contact.sole_length_m = c.number("sole_length_m", p.contact.sole_length_m, 0.0, 10.0, true);
    p.contact.sole_width_m = c.number("sole_width_m", p.contact.sole_width_m, 0.0, 10.0, true);
    c.finish();
  }
  if (root.has("geometry")) {
    ObjectReader g(root.at("geometry"), "$.geometry", source);
    p.geometry.max_hip_ankle_distance_m =
        g.number("max_hip_ankle_distance_m", p.geometry.max_hip_ankle_distance_m, 0.0, 100.0, true);
    p.geometry.min_lateral_gap_m =
        g.number("min_lateral_gap_m", p.geometry.min_lateral_gap_m, 0.0, 10.0);
    p.geometry.swing_clearance_m =
        g.number("swing_clearance_m", p.geometry.swing_clearance_m, 0.0, 10.0);
    p.geometry.min_normal_force_N =
        g.number("min_normal_force_N", p.geometry.min_normal_force_N, 0.0, 1e6);
    g.finish();
  }
  if (root.has("joints")) {
    const json& js = root.at("joints");
    if (!js.is_object()) root.fail("$.joints", "expected an object of joint names");
    for (const auto& [name, v] : js.items()) {
      ObjectReader o(v, "$.joints." + name, source);
      JointLimitOverride ov;
      if (o.has("lower_rad")) ov.lower_rad = o.number("lower_rad", std::nullopt, -1e3, 1e3);
      if (o.has("upper_rad")) ov.upper_rad = o.number("upper_rad", std::nullopt, -1e3, 1e3);
      if (o.has("velocity_radps"))
        ov.velocity_radps = o.number("velocity_radps", std::nullopt, 0.0, 1e4, true);
      if (o.has("effort_Nm")) ov.effort_Nm = o.number("effort_Nm", std::nullopt, 0.0, 1e6, true);
      if (o.has("stall_torque_Nm"))
        ov.stall_torque_Nm = o.number("stall_torque_Nm", std::nullopt, 0.0, 1e6, true);
      if (o.has("no_load_speed_radps"))
        ov.no_load_speed_radps = o.number("no_load_speed_radps", std::nullopt, 0.0, 1e4, true);
      if (o.has("gear_ratio")) ov.gear_ratio = o.number("gear_ratio", std::nullopt, 0.0, 1e5, true);
      if (o.has("torque_constant_NmpA"))
        ov.torque_constant_NmpA = o.number("torque_constant_NmpA", std::nullopt, 0.0, 1e3, true);
      if (o.has("winding_resistance_ohm"))
        ov.winding_resistance_ohm = o.number("winding_resistance_ohm", std::nullopt, 0.0, 1e4);
      if (ov.stall_torque_Nm.has_value() != ov.no_load_speed_radps.has_value())
        o.fail("$.joints." + name,
               "the torque-speed envelope needs both stall_torque_Nm and no_load_speed_radps");
      if (ov.torque_constant_NmpA.has_value() != ov.winding_resistance_ohm.has_value())
        o.fail("$.joints." + name,
               "the motor needs both torque_constant_NmpA and winding_resistance_ohm");
      if (ov.gear_ratio && !ov.torque_constant_NmpA)
        o.fail("$.joints." + name + ".gear_ratio",
               "a gear ratio without the motor's torque_constant_NmpA and "
               "winding_resistance_ohm has no use");
      if (ov.lower_rad && ov.upper_rad && *ov.lower_rad > *ov.upper_rad) {
        o.fail("$.joints." + name, "lower_rad is above upper_rad");
      }
      o.finish();
      s.joints[name] = ov;
    }
  }
  if (root.has("solver")) {
    ObjectReader v(root.at("solver"), "$.solver", source);
    s.solver.max_evaluations = v.integer("max_evaluations", s.solver.max_evaluations, 1, 100000);
    s.solver.ftol_rel = v.number("ftol_rel", s.solver.ftol_rel, 0.0, 1.0);
    s.solver.xtol_rel = v.number("xtol_rel", s.solver.xtol_rel, 0.0, 1.0);
    s.solver.feasibility_tolerance =
        v.number("feasibility_tolerance", s.solver.feasibility_tolerance, 0.0, 1.0, true);
    s.solver.subproblem_rows =
        v.integer("subproblem_rows", s.solver.subproblem_rows, 0, kMaxSubproblemRows);
    if (v.has("algorithm")) {
      const std::string name = v.string("algorithm", std::nullopt);
      const std::optional<SolverAlgorithm> a = solverAlgorithmFromString(name);
      if (!a)
        v.fail("$.solver.algorithm", "'" + name +
                                         "' is not a solver: expected \"sqp\" (GaitStudio's own, "
                                         "the default) or \"slsqp\" (NLopt's)");
      s.solver.algorithm = *a;
    }
    v.finish();
  }
  if (root.has("initial_guess")) {
    const json& g = root.at("initial_guess");
    if (!g.is_array())
      root.fail("$.initial_guess",
                std::string("expected an array of numbers, found ") + g.type_name());
    std::vector<double> P;
    for (size_t i = 0; i < g.size(); ++i) {
      if (!g[i].is_number() || !std::isfinite(g[i].get<double>())) {
        root.fail("$.initial_guess[" + std::to_string(i) + "]", "expected a finite number");
      }
      P.push_back(g[i].get<double>());
    }
    s.initial_guess = P;
  }
  root.finish();
  return s;
}

Study loadStudyFile(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw std::invalid_argument(
        path + (fs::exists(path, ec) ? ": not a regular file" : ": no such study file"));
  }
  const auto bytes = fs::file_size(path, ec);
  if (ec || bytes > kMaxStudyBytes) {
    throw std::invalid_argument(path + ": the study file is unreadable or larger than " +
                                std::to_string(kMaxStudyBytes) + " bytes");
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw std::invalid_argument(path + ": cannot read the study file");
  return parseStudy(text.str(), path);
}

std::string studyToJson(const Study& s) {
  const GaitProblemSettings& p = s.problem;
  json j;
  j["format"] = "gaitstudio.study";
  j["version"] = 1;
  j["model"] = {{"urdf", s.urdf_path}, {"stance_sole", s.stance_sole}};
  if (!s.package_paths.empty()) j["model"]["package_paths"] = s.package_paths;
  if (!s.biped.locked_joints.empty()) j["model"]["locked_joints"] = s.biped.locked_joints;
  for (const auto& [side, sole] :
       {std::pair{"right", &s.biped.right_sole}, std::pair{"left", &s.biped.left_sole}}) {
    if (!*sole) continue;
    const SoleOverride& o = **sole;
    j["model"]["feet"][side] = {{"link", o.link},
                                {"xyz", {o.xyz_m.x(), o.xyz_m.y(), o.xyz_m.z()}},
                                {"rpy", {o.rpy_rad.x(), o.rpy_rad.y(), o.rpy_rad.z()}},
                                {"length_m", o.length_m},
                                {"width_m", o.width_m}};
  }
  for (const auto& [name, pl] : s.biped.payloads) {
    j["model"]["payloads"][name] = {{"link", pl.link},
                                    {"mass_kg", pl.mass_kg},
                                    {"xyz_m", {pl.p_link_m.x(), pl.p_link_m.y(), pl.p_link_m.z()}}};
  }
  j["timing"] = {{"step_duration_s", p.timing.step_duration_s},
                 {"segments", p.timing.segments},
                 {"samples", p.timing.samples}};
  j["speed"] = {
      {"imposed_mps", p.imposed_speed_mps > 0 ? json(p.imposed_speed_mps) : json(nullptr)}};
  j["contact"] = {{"friction_coefficient", p.contact.friction_coefficient},
                  {"sole_length_m", p.contact.sole_length_m},
                  {"sole_width_m", p.contact.sole_width_m}};
  j["geometry"] = {{"max_hip_ankle_distance_m", p.geometry.max_hip_ankle_distance_m},
                   {"min_lateral_gap_m", p.geometry.min_lateral_gap_m},
                   {"swing_clearance_m", p.geometry.swing_clearance_m},
                   {"min_normal_force_N", p.geometry.min_normal_force_N}};
  j["joints"] = json::object();
  for (const auto& [name, o] : s.joints) {
    json jo = json::object();
    if (o.lower_rad) jo["lower_rad"] = *o.lower_rad;
    if (o.upper_rad) jo["upper_rad"] = *o.upper_rad;
    if (o.velocity_radps) jo["velocity_radps"] = *o.velocity_radps;
    if (o.effort_Nm) jo["effort_Nm"] = *o.effort_Nm;
    if (o.stall_torque_Nm) jo["stall_torque_Nm"] = *o.stall_torque_Nm;
    if (o.no_load_speed_radps) jo["no_load_speed_radps"] = *o.no_load_speed_radps;
    if (o.gear_ratio) jo["gear_ratio"] = *o.gear_ratio;
    if (o.torque_constant_NmpA) jo["torque_constant_NmpA"] = *o.torque_constant_NmpA;
    if (o.winding_resistance_ohm) jo["winding_resistance_ohm"] = *o.winding_resistance_ohm;
    j["joints"][name] = jo;
  }
  j["solver"] = {{"max_evaluations", s.solver.max_evaluations},
                 {"ftol_rel", s.solver.ftol_rel},
                 {"xtol_rel", s.solver.xtol_rel},
                 {"feasibility_tolerance", s.solver.feasibility_tolerance}};
  // Written only when set, so that the studies and results written before it are unchanged
  // (a negative value set in memory is written too: reading it back then refuses it).
  if (s.solver.subproblem_rows != 0) j["solver"]["subproblem_rows"] = s.solver.subproblem_rows;
  if (s.solver.algorithm != SolverAlgorithm::Sqp)
    j["solver"]["algorithm"] = toString(s.solver.algorithm);
  j["initial_guess"] = s.initial_guess ? json(*s.initial_guess) : json(nullptr);
  return j.dump(2) + "\n";
}

void saveStudyFile(const Study& s, const std::string& path) {
  writeFileAtomically(path, studyToJson(s));
}

}  // namespace gs
