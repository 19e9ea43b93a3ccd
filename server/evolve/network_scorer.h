#pragma once

#include <memory>

#include "common/result.h"
#include "server/evolve/score_network.h"
#include "server/session/machine_scorer.h"
#include "server/session/session_engine.h"
#include "server/space/dance_space.h"
#include "sim/robot/robot_model.h"

namespace odori::evolve {

/// The settings the session's machine evaluator trains with: small and quick, since it trains
/// again from scratch on every human score at the end of each generation.
NetworkSettings SessionNetworkSettings(std::uint64_t seed);

/// The machine evaluator of semi-interactive evolution: an ensemble of back-propagation
/// networks on the posture's features (joint values, symmetry, novelty, COM margin), predicting
/// each criterion's panel score with the ensemble's spread as its uncertainty. `space` and
/// `model` must outlive it. Error when the robot has no feet (no COM margin).
Result<std::shared_ptr<session::MachineScorer>> MakeNetworkScorer(
    const space::DanceSpace& space, const robot::RobotModel& model, std::size_t criteria,
    std::uint64_t seed, int members = 5);

/// A machine evaluator as `MachineScorer::ToJson` saved it, predicting exactly as it did, for the
/// same space and robot. Error naming what does not fit (another format, other criteria, other
/// features).
Result<std::shared_ptr<session::MachineScorer>> RestoreNetworkScorer(const space::DanceSpace& space,
                                                                    const robot::RobotModel& model,
                                                                    const std::string& text);

/// The machine evaluator a session's configuration asks for (its criteria, its seed), or null
/// when it asks for none.
Result<std::shared_ptr<session::MachineScorer>> ScorerForSession(
    const space::DanceSpace& space, const robot::RobotModel& model,
    const session::SessionConfig& config);

}  // namespace odori::evolve
