#pragma once

#include <string>
#include <vector>

#include "common/result.h"
#include "server/space/dance_space.h"
#include "server/space/routine_export.h"

namespace odori::space {

/// One file of an exported project: its path inside the project folder ("/" between folders)
/// and its bytes.
struct ProjectFile {
  std::string path;
  std::string text;
};

/// Choregraphe's frame rate for exported timelines.
inline constexpr int kChoregrapheFps = 25;

/// A routine as a Choregraphe project a NAO user opens and plays: "<name>.pml" listing
/// "behavior_1/behavior.xar", "manifest.xml", and the behavior: a root box whose diagram holds
/// one Timeline box (named after the routine) linked from the root's onStart to its onStopped,
/// with one ActuatorCurve per space joint (degrees, unit 0; hands 0..1, unit 1) at 25 fps and a
/// key at each step's posture (the raw keyposes, as the other formats), at frame
/// round((lead_in + time) * 25), at least 1 and one past the previous key's when steps are
/// closer than a frame. `<name>` is the routine's name with characters other than letters,
/// digits, '-', '_' and '.' replaced by '_'. Errors name a missing posture or an empty routine.
Result<std::vector<ProjectFile>> ExportChoregrapheProject(const DanceSpace& space,
                                                          const Routine& routine,
                                                          const ExportOptions& options = {});

/// Any sampled motion (a planned trajectory, RoutineKeyframes) as such a project: a key per
/// frame, placed as above; `notes` are XML comments at the top of behavior.xar. Errors for a
/// motion without frames or with frames of the wrong size.
Result<std::vector<ProjectFile>> WriteChoregrapheProject(const DanceSpace& space,
                                                         const SampledMotion& motion,
                                                         const ExportOptions& options = {});

/// The project's file name stem for a routine name (see ExportChoregrapheProject).
std::string ChoregrapheProjectName(const std::string& routine_name);

}  // namespace odori::space
