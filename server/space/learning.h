#pragma once

#include <string>
#include <vector>

#include "common/result.h"
#include "server/space/dance_space.h"
#include "server/space/demonstration.h"
#include "sim/robot/robot_model.h"

namespace odori::space {

/// What learning one demonstration added.
struct LearnReport {
  std::string demonstration;
  bool already_learned = false;            ///< the same bytes were learned before: nothing added
  std::vector<std::int64_t> new_elements;  ///< per limb
  std::vector<std::int64_t>
      known_elements;  ///< per limb: poses whose element was Same as a stored one
  std::int64_t postures = 0;
  bool routine = false;
  std::vector<std::string> warnings;
};

/// Learns a validated demonstration (the PSI-based imitation of the paper): each pose gives, for
/// every limb whose joints it all drives, a learned element unless a stored element of that limb
/// is Same (Eq. 3); a pose that covers every limb becomes a learned posture; the postures at the
/// pose times become a learned routine. Mimic joints are set from their masters (NAO:
/// RHipYawPitch follows LHipYawPitch), with a warning where the file disagreed.
/// The demonstration's adjustments are kept with its record. Values are compared with the
/// domains at their precision (kDomainPrecision): a value on the robot's limit is on the bound.
/// All or nothing: on an Error (a value outside a space domain narrower than the robot's
/// limits, which readers clamp unless reading strictly) the space is unchanged.
Result<LearnReport> Learn(DanceSpace* space, const robot::RobotModel& robot,
                          const Demonstration& demo);

/// One demonstration read from a file and what learning it did.
struct LearnedFile {
  Demonstration demonstration;
  LearnReport report;
};

/// Reads and learns several demonstration files (LoadDemonstrations: a Choregraphe behavior or
/// project gives one demonstration per motion timeline), all or nothing: if any file is
/// unreadable or invalid, or (read strictly) outside the robot's limits or the space's domains,
/// the space is left as it was and the Error names it. One entry per demonstration, in order.
Result<std::vector<LearnedFile>> LearnFiles(DanceSpace* space, const robot::RobotModel& robot,
                                            const std::vector<std::filesystem::path>& files,
                                            const ReadOptions& options = {});

}  // namespace odori::space
