#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "common/result.h"
#include "server/space/dance_space.h"
#include "server/space/demonstration.h"
#include "sim/robot/robot_model.h"

namespace odori::space {

/// Reads a Choregraphe behavior (`.xar`): one demonstration per motion timeline (an enabled
/// Timeline whose ActuatorList has an unmuted curve with keys), in the order the behavior plays
/// them: from the root box's onStart (and onLoad) along the Links, box after box, a box's
/// nested diagrams (its BehaviorLayer keyframes) after the box itself; timelines no Link reaches
/// come last, with a note that Choregraphe never plays them. Each timeline's poses are the
/// frames where some curve has a key (from start_frame up to end_frame, if positive), every
/// other curve evaluated there by Choregraphe's curves (choregraphe_curve.h) and held before its
/// first key and after its last; a key's time is frame / fps, as Choregraphe's own Python
/// export writes it. Units: `unit` 0 degrees, 1 the robot's own (hands 0..1), -1 hands 0..1
/// and degrees otherwise, as the runtime reads them. Values and joints the robot lacks are
/// treated as ReadOptions say. Names are "<label>/<box path>" (boxes below the root, "/"
/// between); `label` names the project and behavior. Errors name the file, line and box: bad
/// XML, no motion timeline, keys out of order, a bad fps, unit or interpolation.
Result<std::vector<Demonstration>> ReadChoregrapheBehavior(
    std::string_view text, const std::string& source, const std::string& label,
    const robot::RobotModel& robot, const SpaceDefinition& space, const ReadOptions& options = {});

/// The label of a behavior read alone: its file's stem, or for the usual "behavior.xar" the
/// name of its folder ("behavior_1").
std::string ChoregrapheBehaviorLabel(const std::filesystem::path& xar);

/// Reads a Choregraphe project: a `.pml` file, or a folder holding exactly one. Every behavior
/// the project lists (`BehaviorDescription src= xar=`) is read as ReadChoregrapheBehavior does,
/// labelled "<project>/<behavior folder>"; behaviors without motion are passed over. All or
/// nothing: Error if a listed behavior cannot be read or none has a motion timeline.
Result<std::vector<Demonstration>> LoadChoregrapheProject(const std::filesystem::path& path,
                                                          const robot::RobotModel& robot,
                                                          const SpaceDefinition& space,
                                                          const ReadOptions& options = {});

}  // namespace odori::space
