#pragma once

#include <string>

#include "common/result.h"
#include "server/app/space_access.h"
#include "server/space/demonstration.h"
#include "server/space/learning.h"

namespace odori::app {

/// Prints what learning one demonstration added, per limb, and its warnings on stderr.
void PrintLearnReport(const space::DanceSpace& s, const space::LearnReport& r,
                      const space::Demonstration& demo);

/// Saves the opened space to its store and prints what was added (db names it).
Result<void> Store(OpenedSpace* o, const std::string& db);

}  // namespace odori::app
