#include "server/evolve/balance_screen.h"

#include <map>
#include <memory>

#include "server/space/robot_pose.h"
#include "sim/balance/compensation.h"
#include "sim/balance/support.h"

namespace odori::evolve {

Result<session::CandidateScreen> StaticBalanceScreen(const space::DanceSpace& space,
                                                     const robot::RobotModel& model,
                                                     double margin) {
  ODORI_ASSIGN_OR_RETURN(feet, balance::FindFeet(model));
  auto ik = std::make_shared<balance::LegIk>(model, feet);
  auto decided = std::make_shared<std::map<session::Genome, bool>>();
  return session::CandidateScreen(
      [&space, &model, ik, decided, margin](const session::Genome& genome) {
        if (auto it = decided->find(genome); it != decided->end()) return it->second;
        space::Posture posture;
        posture.elements = genome;
        auto q = space::ToConfiguration(space, model, space.PostureRobotValues(posture));
        const bool stands = q.ok() && balance::CompensateStatic(*ik, *q, margin).balanced;
        decided->emplace(genome, stands);
        return stands;
      });
}

}  // namespace odori::evolve
