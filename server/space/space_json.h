#pragma once

#include <ostream>
#include <string_view>

#include "common/result.h"
#include "server/space/dance_space.h"

namespace odori::space {

/// Writes the whole space as an `odori-space` JSON document (docs/FORMATS.md): definition,
/// robot, demonstrations, every element with its provenance, postures and routines.
void WriteSpaceJson(const DanceSpace& space, std::ostream& out);

/// Reads an `odori-space` document back, checking it like any untrusted input: a valid
/// definition, element values inside the domains, increasing unique ids, parents, demonstrations,
/// postures and routine steps that exist. Errors name the field (e.g. "elements[12].values[3]").
Result<DanceSpace> ReadSpaceJson(std::string_view text, std::string_view source);

}  // namespace odori::space
