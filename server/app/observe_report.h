#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "common/result.h"
#include "renders/chart.h"
#include "renders/image.h"
#include "server/observe/observation.h"
#include "sim/robot/robot_model.h"

namespace odori::app {

/// Why the keyposes are on the rhythm they are on, as a sentence: no music given; the music
/// followed, or not, with how many of the dancer's pauses fell on its beats out of how many.
std::string RhythmReason(const observe::RhythmChoice& rhythm);

/// The observation as report.json: how the skeleton was mapped, the rhythm used (music or
/// motion, its tempo and why, both rhythms' beats), tempo and beats, keyposes (time, beat,
/// frame, leg task, NAO's joint angles in degrees), leg tasks with their skill parameters, and
/// how much NAO could not follow (frames at a limit or moved by an anti-collision table, worst
/// bone errors).
nlohmann::json ObservationJson(const observe::Observation& o, const robot::RobotModel& nao);

/// The skeleton map as report.json's "skeleton": the pose its directions were read in ("rest"
/// or "frame <n>", counted from 0) and, per role, its joint and how it was found
/// (`{"hips": {"joint": "Hips", "found_by": "named (MotionBuilder/Mixamo)"}, ...}`).
nlohmann::json SkeletonJson(const observe::SkeletonMap& map);

/// The skeleton map for the terminal: one line for the trunk, one per limb, each role's joint
/// and how it was found (said once per line when its roles agree).
std::string SkeletonText(const observe::SkeletonMap& map);

/// The timeline: each speed sequence over time as a share of the fastest one's typical (95th
/// percentile) speed, its pause candidates as dashes, the whole body's holds as bars, the beats of
/// the rhythm used as ticks (the other rhythm's, when there are two, as fainter ticks below them),
/// the keyposes as numbered lines (a star where a long stretch without a pause was filled) and the
/// leg tasks as bars; under it, which rhythm, its tempo and why.
renders::Chart ObservationTimeline(const observe::Observation& o, const std::string& title);

/// Each keypose rendered on NAO (three-quarter view), captioned with its number, time, beat and
/// leg task, on a contact sheet `cell` pixels square per keypose.
Result<renders::Image> KeyposeSheet(const observe::Observation& o, const robot::RobotModel& nao,
                                    int cell = 320);

}  // namespace odori::app
