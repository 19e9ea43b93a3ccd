#pragma once

#include <string>
#include <vector>

#include "server/observe/observation.h"
#include "server/space/dance_space.h"
#include "server/space/demonstration.h"

namespace odori::observe {

/// An observation as a demonstration the space learns like any other (space::Learn): one pose
/// per keypose, at its beat's time, over every movable joint of NAO, named
/// "keypose <k> (beat <b>; frame <f>; <leg task>)" so that each element's provenance (the
/// demonstration and the pose) says where in the capture it came from. Values outside the
/// space's domains (which may be narrower than NAO's limits) are moved in, each noted in
/// `clamped`. `content_hash` identifies the capture and music bytes.
space::Demonstration ObservedDemonstration(const Observation& observation,
                                           const robot::RobotModel& nao,
                                           const space::SpaceDefinition& space,
                                           const std::string& name, const std::string& source,
                                           const std::string& content_hash,
                                           std::vector<std::string>* clamped);

}  // namespace odori::observe
