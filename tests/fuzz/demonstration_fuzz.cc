// Any bytes as a demonstration, in every format (odori JSON, Webots .motion, a Choregraphe
// behavior .xar; and as a Choregraphe project .pml), read against the bundled NAO space,
// clamping and strictly: the parsers never crash, and what they accept
// has one value per joint in every pose, within the robot's limits, and times that never go back.
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string_view>

#include "server/space/choregraphe_behavior.h"
#include "server/space/choregraphe_xml.h"
#include "server/space/demonstration.h"
#include "server/space/space_config.h"

namespace {

struct Nao {
  odori::space::SpaceDefinition definition;
  odori::robot::RobotModel model;
};
std::unique_ptr<Nao> nao;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  auto loaded = odori::space::LoadSpaceConfig(ODORI_DATA_DIR "/spaces/nao_tibetan_tap.json");
  if (!loaded.ok()) std::abort();
  auto robot = odori::space::LoadRobotContext(loaded->definition.robot);
  if (!robot.ok()) std::abort();
  nao = std::make_unique<Nao>(Nao{loaded->definition, robot->model});
  return 0;
}

static void Check(const odori::space::Demonstration& d);

static void Check(const odori::Result<odori::space::Demonstration>& d) {
  if (!d.ok()) {
    if (d.error().message.empty()) std::abort();
    return;
  }
  Check(*d);
}

static void Check(const odori::space::Demonstration& d) {
  if (d.poses.empty() || d.joints.empty()) std::abort();
  double last = -1e300;
  for (const odori::space::DemoPose& pose : d.poses) {
    if (pose.values.size() != d.joints.size()) std::abort();
    if (pose.time < last) std::abort();
    last = pose.time;
  }
  // Whatever was accepted lies within the robot's limits, clamped or not.
  for (std::size_t c = 0; c < d.joints.size(); ++c) {
    const odori::robot::Joint& j = nao->model.joints()[*nao->model.FindJoint(d.joints[c])];
    for (const odori::space::DemoPose& pose : d.poses)
      if (pose.defined[c] && (pose.values[c] < j.lower - 1e-6 || pose.values[c] > j.upper + 1e-6))
        std::abort();
  }
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (1u << 16)) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  odori::space::ReadOptions strict;
  strict.strict = true;
  for (const odori::space::ReadOptions& options : {odori::space::ReadOptions{}, strict}) {
    Check(odori::space::ParseDemonstrationJson(text, "fuzz.json", nao->model, nao->definition,
                                               options));
    Check(
        odori::space::ParseWebotsMotion(text, "fuzz.motion", nao->model, nao->definition, options));
    auto behavior = odori::space::ReadChoregrapheBehavior(text, "fuzz.xar", "fuzz", nao->model,
                                                          nao->definition, options);
    if (behavior.ok()) {
      if (behavior->empty()) std::abort();  // a behavior without motion is an Error
      for (const odori::space::Demonstration& d : *behavior) Check(d);
    } else if (behavior.error().message.empty()) {
      std::abort();
    }
  }
  auto project = odori::space::choregraphe::ParsePml(text, "fuzz.pml");
  if (!project.ok() && project.error().message.empty()) std::abort();
  return 0;
}
