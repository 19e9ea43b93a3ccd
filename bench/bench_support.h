#pragma once

#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "server/space/learning.h"
#include "server/space/space_config.h"

namespace odori::bench {

/// The bundled paper case with its demonstrations learned; exits on a broken checkout.
struct BundledCase {
  space::SpaceDefinition definition;
  space::RobotContext robot;
  space::DanceSpace learned;
};

inline const BundledCase& Bundled() {
  static const BundledCase b = [] {
    const std::string data = ODORI_BENCH_DATA_DIR;
    auto def = space::LoadSpaceConfig(data + "/spaces/nao_tibetan_tap.json");
    if (!def.ok()) {
      std::fprintf(stderr, "%s\n", def.error().ToString().c_str());
      std::exit(1);
    }
    auto robot = space::LoadRobotContext(def->definition.robot);
    if (!robot.ok()) std::exit(1);
    space::DanceSpace s(def->definition);
    auto learned = space::LearnFiles(&s, robot->model,
                                     {data + "/demos/tibetan_tap/tap_phrase_a.json",
                                      data + "/demos/tibetan_tap/tap_phrase_b.motion"});
    if (!learned.ok()) std::exit(1);
    return BundledCase{def->definition, std::move(*robot), std::move(s)};
  }();
  return b;
}

/// Peak resident set size of this process so far, in MiB.
inline double PeakRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

}  // namespace odori::bench
