// URDF text: Model::loadUrdfString (what loadUrdfFile calls on the file's text: our XML
// prechecks, urdfdom's parse, our model checks), then both stance-rooted chains as the app's
// RobotScene builds them, and the inspect summary without meshes.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "fuzz_support.hpp"
#include "model/chain.hpp"
#include "model/model.hpp"
#include "run/model_summary.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  try {
    const gs::Model model =
        gs::Model::loadUrdfString(xml, "fuzz.urdf", GAITSTUDIO_MODELS_DIR "/spejbl");
    gs::fuzz::check(
        model.rootLink() >= 0 && model.rootLink() < static_cast<int>(model.links().size()),
        "root link out of range");
    gs::fuzz::check(model.joints().size() + 1 == model.links().size(),
                    "a tree has one joint fewer than links");
    gs::fuzz::check(model.zeroPosePoses().size() == model.links().size(), "zero posture size");
    for (const char* sole : {"r_sole", "l_sole"}) {
      const gs::StanceChain chain = gs::StanceChain::build(model, sole);
      gs::fuzz::check(chain.totalMass_kg() > 0.0, "chain without mass");
      const gs::ModelSummary s = gs::summarize(model, chain, {});
      gs::fuzz::check(s.chain.size() == gs::kChainJoints, "summary chain size");
    }
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
