#pragma once

#include <string>

#include "common/result.h"
#include "server/app/space_access.h"
#include "server/space/demonstration.h"
#include "server/space/learning.h"

namespace odori::app {

/// Prints what learning one demonstration added, per limb, what reading it clamped, skipped
/// or noted (PrintAdjustments), and its warnings on stderr.
void PrintLearnReport(const space::DanceSpace& s, const space::LearnReport& r,
                      const space::Demonstration& demo);

/// Prints a demonstration's clamping report, skipped joints and notes, one indented line each.
void PrintAdjustments(const space::DemonstrationAdjustments& a);

/// Saves the opened space to its store and prints what was added (db names it).
Result<void> Store(OpenedSpace* o, const std::string& db);

}  // namespace odori::app
