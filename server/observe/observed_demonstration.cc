#include "server/observe/observed_demonstration.h"

#include <algorithm>
#include <map>

#include "common/text.h"
#include "server/space/units.h"

namespace odori::observe {

space::Demonstration ObservedDemonstration(const Observation& o, const robot::RobotModel& nao,
                                           const space::SpaceDefinition& def,
                                           const std::string& name, const std::string& source,
                                           const std::string& content_hash,
                                           std::vector<std::string>* clamped) {
  space::Demonstration d;
  d.name = name;
  d.format = "bvh-observation";
  d.source = source;
  d.content_hash = content_hash;
  std::vector<int> domain;  // per column: the space's joint, or -1
  for (int q = 0; q < nao.num_positions(); ++q) {
    const std::string& joint = nao.joints()[static_cast<std::size_t>(nao.position_joints()[q])].name;
    d.joints.push_back(joint);
    auto k = def.FindJoint(joint);
    domain.push_back(k ? *k : -1);
  }
  std::map<std::string, int> clamp_counts;
  for (std::size_t i = 0; i < o.keyposes.size(); ++i) {
    const ObservedKeypose& k = o.keyposes[i];
    space::DemoPose pose;
    // No commas: pose names travel into Webots .motion rows.
    pose.name = "keypose " + std::to_string(i + 1) + " (beat " + std::to_string(k.beat + 1) +
                "; frame " + std::to_string(k.frame) + "; " +
                LegTaskName(o.leg_tasks[k.leg_task].kind) + ")";
    pose.time = k.time;
    for (std::size_t c = 0; c < d.joints.size(); ++c) {
      double v = k.q[static_cast<Eigen::Index>(c)];
      if (domain[c] >= 0) {
        const space::JointDomain& dom = def.joints[static_cast<std::size_t>(domain[c])];
        const double in_space = space::FromRobot(dom.unit, v);
        const double inside = std::clamp(in_space, dom.lower, dom.upper);
        if (inside != in_space) {
          ++clamp_counts[dom.name];
          v = space::ToRobot(dom.unit, inside);
        }
      }
      pose.values.push_back(v);
      pose.defined.push_back(true);
    }
    d.poses.push_back(std::move(pose));
  }
  if (clamped)
    for (const auto& [joint, count] : clamp_counts)
      clamped->push_back(joint + ": moved into the space's domain in " + std::to_string(count) +
                         " of " + std::to_string(o.keyposes.size()) + " keyposes");
  return d;
}

}  // namespace odori::observe
