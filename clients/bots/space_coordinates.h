#pragma once

#include <memory>

#include "clients/bots/simulated_evaluator.h"
#include "server/space/dance_space.h"

namespace odori::bots {

/// Every element of a space, its joint values scaled to [0, 1] by their domains, and which were
/// learned from dancers: what a simulated taste that judges postures by their looks needs.
std::shared_ptr<const ElementCoordinates> CoordinatesOf(const space::DanceSpace& space);

}  // namespace odori::bots
