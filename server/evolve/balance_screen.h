#pragma once

#include "common/result.h"
#include "server/session/evolution.h"
#include "server/space/dance_space.h"
#include "sim/robot/robot_model.h"

namespace odori::evolve {

/// The balance check candidates pass before anyone sees them: the posture, standing on the
/// ground, keeps its centre of mass over the support polygon by `margin` metres, as it is or
/// once static compensation has moved its legs (sim/balance). Deterministic; remembers what it
/// has decided. `space` and `model` must outlive the screen. Error when the model has no feet.
Result<session::CandidateScreen> StaticBalanceScreen(const space::DanceSpace& space,
                                                     const robot::RobotModel& model,
                                                     double margin = 0.005);

}  // namespace odori::evolve
