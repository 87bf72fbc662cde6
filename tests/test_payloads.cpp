// Payloads (issue #16, model.payloads): a point mass fixed in a link, added to the model. A
// payload of 0 kg changes nothing; a payload adds exactly its mass and moment, as KDL sees the
// same mass written into the URDF as a link of its own on a fixed joint; bad payloads are
// refused in words; a payload's mass is a map setting.

#include <gtest/gtest.h>

#include <kdl/chainidsolver_recursive_newton_euler.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "dynamics/dynamics.hpp"
#include "io/study.hpp"
#include "kdl_oracle.hpp"
#include "model/biped.hpp"
#include "run/design_map.hpp"
#include "run/prepared_study.hpp"
#include "test_support.hpp"

namespace gs::test {
namespace {

using json = nlohmann::json;

BipedSettings withPayloads(std::map<std::string, Payload> payloads) {
  BipedSettings s;
  s.payloads = std::move(payloads);
  return s;
}

/// SPEJBL's URDF with each payload written in as a link of its own (the point mass, no
/// inertia of its own) on a fixed joint at the payload's point: what KDL reads.
std::string urdfWithPayloadLinks(const std::map<std::string, Payload>& payloads) {
  std::string urdf = slurp(spejblUrdf());
  std::ostringstream extra;
  extra.precision(17);
  for (const auto& [name, p] : payloads) {
    extra << "  <link name=\"payload_" << name << "\">\n"
          << "    <inertial><origin xyz=\"0 0 0\"/><mass value=\"" << p.mass_kg << "\"/>"
          << "<inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/></inertial>\n"
          << "  </link>\n"
          << "  <joint name=\"payload_" << name << "_joint\" type=\"fixed\">\n"
          << "    <parent link=\"" << p.link << "\"/><child link=\"payload_" << name << "\"/>\n"
          << "    <origin xyz=\"" << p.p_link_m.x() << ' ' << p.p_link_m.y() << ' '
          << p.p_link_m.z() << "\" rpy=\"0 0 0\"/>\n"
          << "  </joint>\n";
  }
  const size_t end = urdf.rfind("</robot>");
  EXPECT_NE(end, std::string::npos);
  urdf.insert(end, extra.str());
  return urdf;
}

TEST(Payload, OfZeroKilogramsChangesNothing) {
  const Model urdf = Model::loadUrdfFile(spejblUrdf());
  const Biped bare = analyseBiped(urdf);
  const Biped zero = analyseBiped(urdf, withPayloads({{"box", {"torso", 0.0, {0.01, 0, 0.05}}}}));
  ASSERT_EQ(bare.model.links().size(), zero.model.links().size());
  for (size_t l = 0; l < bare.model.links().size(); ++l) {
    const auto& a = bare.model.links()[l].inertial;
    const auto& b = zero.model.links()[l].inertial;
    ASSERT_EQ(a.has_value(), b.has_value()) << bare.model.links()[l].name;
    if (!a) continue;
    EXPECT_EQ(a->mass_kg, b->mass_kg);
    EXPECT_EQ(a->p_L_com_m, b->p_L_com_m);
    EXPECT_EQ(a->I_com_L_kgm2, b->I_com_L_kgm2);
  }
  EXPECT_EQ(bare.report.total_mass_kg, zero.report.total_mass_kg);
  EXPECT_EQ(zero.report.payload_mass_kg, 0.0);
}

TEST(Payload, AddsExactlyItsMassAndMomentAsKdlSeesItInTheUrdf) {
  // One on the trunk, off its COM; one on the stance shin and one on the swing foot, so that
  // both the chain's stance half (reversed) and its swing half carry one.
  const std::map<std::string, Payload> payloads = {
      {"battery", {"torso", 0.8, {0.02, -0.01, 0.06}}},
      {"sensor", {"r_shin", 0.05, {0.01, 0.015, -0.03}}},
      {"weight", {"l_foot", 0.12, {-0.02, 0.0, 0.01}}}};
  const auto dir = std::filesystem::temp_directory_path() / "gaitstudio-payload-kdl";
  std::filesystem::create_directories(dir);
  const std::string urdf_path = (dir / "spejbl_with_payload_links.urdf").string();
  { std::ofstream(urdf_path) << urdfWithPayloadLinks(payloads); }
  const Model urdf = Model::loadUrdfFile(spejblUrdf());
  const Biped biped = analyseBiped(urdf, withPayloads(payloads));
  EXPECT_NEAR(biped.report.total_mass_kg, urdf.totalMass_kg() + 0.97, 1e-12);
  EXPECT_NEAR(biped.report.payload_mass_kg, 0.97, 1e-15);
  EXPECT_NEAR(biped.model.totalMass_kg(), urdf.totalMass_kg() + 0.97, 1e-12);

  for (const char* sole : {"r_sole", "l_sole"}) {
    SCOPED_TRACE(sole);
    const StanceChain chain = StanceChain::build(biped.model, sole);
    const KdlOracle o = buildKdlOracle(urdf_path, sole);
    ASSERT_EQ(o.chain.getNrOfJoints(), 18u);
    KDL::ChainIdSolver_RNE rne(o.chain, KDL::Vector(0, 0, -9.81));
    std::mt19937_64 rng(17);
    double worst_torque = 0, worst_wrench = 0;
    ChainData d;
    for (int s = 0; s < 300; ++s) {
      const RandomState x = randomState(chain, rng);
      KDL::JntArray q(18), qd(18), qdd(18), tau(18);
      for (int i = 0; i < 12; ++i) {
        q(6 + i) = x.q[i];
        qd(6 + i) = x.qd[i];
        qdd(6 + i) = x.qdd[i];
      }
      KDL::Wrenches fext(o.chain.getNrOfSegments(), KDL::Wrench::Zero());
      ASSERT_GE(rne.CartToJnt(q, qd, qdd, fext, tau), 0);
      inverseDynamics(chain, d, x.q, x.qd, x.qdd);
      for (int i = 0; i < 12; ++i)
        worst_torque = std::max(worst_torque, std::abs(d.torque_Nm[i] - tau(6 + i)));
      for (int i = 0; i < 3; ++i) {
        worst_wrench = std::max(worst_wrench, std::abs(d.ground.force_S_N[i] - tau(i)));
        worst_wrench = std::max(worst_wrench, std::abs(d.ground.moment_S_Nm[i] - tau(3 + i)));
      }
      ASSERT_TRUE(d.torque_Nm.allFinite());
    }
    EXPECT_LT(worst_torque, 1e-9) << "worst joint torque difference (N m)";
    EXPECT_LT(worst_wrench, 1e-9) << "worst ground wrench difference (N, N m)";
  }

  // At rest, the payloads' weight is in the ground force, exactly.
  const StanceChain bare_chain = StanceChain::build(analyseBiped(urdf).model, "r_sole");
  const StanceChain chain = StanceChain::build(biped.model, "r_sole");
  ChainData bare, loaded;
  const Vector12d zero = Vector12d::Zero();
  inverseDynamics(bare_chain, bare, zero, zero, zero);
  inverseDynamics(chain, loaded, zero, zero, zero);
  EXPECT_NEAR(loaded.ground.force_S_N.z() - bare.ground.force_S_N.z(), 0.97 * 9.81, 1e-9);
  std::filesystem::remove_all(dir);
}

TEST(Payload, BadPayloadsAreRefusedInWords) {
  const std::string study = slurp(paperStudyPath());
  auto withModelPayloads = [&](const json& payloads) {
    json j = json::parse(study);
    j["model"]["payloads"] = payloads;
    return j.dump();
  };
  auto parse = [&](const json& payloads) {
    return refusal([&] { parseStudy(withModelPayloads(payloads), "s.json"); });
  };
  EXPECT_NE(parse({{"box", {{"link", "torso"}, {"mass_kg", -0.1}}}})
                .find("$.model.payloads.box.mass_kg: -0.1 is out of range"),
            std::string::npos);
  EXPECT_NE(parse({{"box", {{"link", "torso"}}}}).find("$.model.payloads.box.mass_kg: missing"),
            std::string::npos);
  EXPECT_NE(parse({{"box", {{"mass_kg", 0.1}}}}).find("$.model.payloads.box.link: missing"),
            std::string::npos);
  EXPECT_NE(parse({{"box", {{"link", "torso"}, {"mass_kg", 0.1}, {"xyz_m", {0, 1}}}}})
                .find("$.model.payloads.box.xyz_m: expected an array of 3 numbers"),
            std::string::npos);
  EXPECT_NE(parse({{"box", {{"link", "torso"}, {"mass_kg", 0.1}, {"colour", "red"}}}})
                .find("$.model.payloads.box.colour: unknown key"),
            std::string::npos);
  EXPECT_NE(parse({{"a.b", {{"link", "torso"}, {"mass_kg", 0.1}}}}).find("hold no '.'"),
            std::string::npos);
  EXPECT_NE(parse(json::array()).find("$.model.payloads: expected an object"), std::string::npos);

  const Model urdf = Model::loadUrdfFile(spejblUrdf());
  EXPECT_EQ(refusal([&] {
              analyseBiped(urdf, withPayloads({{"box", {"nope", 0.1, {}}}}));
            }),
            "payload 'box': no link 'nope' in the URDF");
  // A free base's dummy root is dropped with it: a payload there would vanish.
  std::string floating = slurp(spejblUrdf());
  const size_t at = floating.find("<link name=\"base_link\"");
  ASSERT_NE(at, std::string::npos);
  floating.insert(at,
                  "<link name=\"world\"/><joint name=\"floating_base\" type=\"floating\">"
                  "<parent link=\"world\"/><child link=\"base_link\"/></joint>\n");
  const Model free_base = Model::loadUrdfString(floating, "floating.urdf",
                                                std::filesystem::path(spejblUrdf()).parent_path());
  const std::string dropped = refusal([&] {
    analyseBiped(free_base, withPayloads({{"box", {"world", 0.1, {}}}}));
  });
  EXPECT_NE(dropped.find("payload 'box': link 'world' is above the free base"), std::string::npos)
      << dropped;
}

TEST(Payload, RoundTripsThroughTheStudyFileAndIsAMapSetting) {
  json j = json::parse(slurp(paperStudyPath()));
  j["model"]["payloads"] = {
      {"battery", {{"link", "torso"}, {"mass_kg", 0.2}, {"xyz_m", {0, 0, 0.04}}}}};
  const Study s = parseStudy(j.dump(), "s.json");
  ASSERT_EQ(s.biped.payloads.count("battery"), 1u);
  EXPECT_EQ(s.biped.payloads.at("battery").mass_kg, 0.2);
  EXPECT_EQ(s.biped.payloads.at("battery").p_link_m, Eigen::Vector3d(0, 0, 0.04));
  EXPECT_EQ(studyToJson(parseStudy(studyToJson(s), "again")), studyToJson(s));

  const auto dir = std::filesystem::temp_directory_path() / "gaitstudio-payload-study";
  std::filesystem::create_directories(dir);
  j["model"]["urdf"] = spejblUrdf();
  const std::string path = (dir / "payload.json").string();
  { std::ofstream(path) << j.dump(1); }
  const auto base = PreparedStudy::loadFile(path);
  EXPECT_NEAR(base->biped().total_mass_kg - base->biped().payload_mass_kg,
              Model::loadUrdfFile(spejblUrdf()).totalMass_kg(), 1e-12);
  const std::vector<std::string> keys = mapKeys(*base);
  EXPECT_NE(std::find(keys.begin(), keys.end(), "model.payloads.battery.mass_kg"), keys.end());
  const Study heavier =
      studyWithSetting(base->study(), base->chain(), "model.payloads.battery.mass_kg", 0.5);
  EXPECT_EQ(heavier.biped.payloads.at("battery").mass_kg, 0.5);
  // The point's model is prepared again, with the new mass in it.
  const auto point = base->withStudy(heavier);
  EXPECT_NEAR(point->biped().total_mass_kg - base->biped().total_mass_kg, 0.3, 1e-12);
  EXPECT_NE(refusal([&] {
              studyWithSetting(base->study(), base->chain(), "model.payloads.battery.mass_kg",
                               -1.0);
            }).find("$.model.payloads.battery.mass_kg: -1 is out of range"),
            std::string::npos);
  // The half-step gait needs a mirror-symmetric robot: a payload off the trunk's plane of
  // symmetry is refused as any asymmetric robot is (docs/own-robot.md, "Symmetry").
  j["model"]["payloads"]["battery"]["xyz_m"] = {0, 0.03, 0.04};
  { std::ofstream(path) << j.dump(1); }
  const std::string off = refusal([&] { PreparedStudy::loadFile(path); });
  EXPECT_NE(off.find("symmetr"), std::string::npos) << off;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace gs::test
