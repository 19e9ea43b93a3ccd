#pragma once

#include <vector>

#include "server/session/evolution.h"
#include "server/session/machine_routing.h"
#include "server/session/random.h"
#include "server/space/dance_space.h"

namespace odori::session {

/// How a posture session's next generation is chosen from the one just scored (`scored`, in
/// candidate order): plain evolution (NextGeneration), or, once the machine evaluator has
/// learned (two samples on) and chooses from a pool of more than one, the elite as people
/// scored them and then, in turn, the genomes it rates highest counting its uncertainty in
/// their favour, bred `ahead` generations on those bounds, and the best one step away; never a
/// genome people have scored already. Sessions journaled before `ahead` (0) take the highest
/// bounds of one bred pool. When the machine is `varying()` (the panel could not tell the last
/// candidates apart, or has yet to be measured on bred ones), the generation is half as large
/// (unless, with `full_when_trusted`, the machine is trusted with it) and more varied: wider
/// mutation, bred genomes kept apart from each other in half the limbs, and half of what
/// follows the elite certain to be mutated far afield; with `screen`, those are the machine's
/// highest bounds of many mutated anywhere in a limb (docs/EVOLUTION.md). With `elite_by_people` the elite of a
/// generation bred ahead are the genomes people scored highest in the session. `machine` is
/// null without a machine evaluator. Precondition: as NextGeneration's.
std::vector<Genome> BreedNextGeneration(const space::DanceSpace& space,
                                        const std::vector<Scored>& scored,
                                        const EvolutionSettings& settings,
                                        const MachineRouting* machine, Random* random);

}  // namespace odori::session
