#pragma once
// score.submit is most of what a server reads (one per rating), and building a JSON tree for it
// was the largest single cost of reading one. Its usual shape is read here directly instead.

#include <optional>
#include <string_view>

#include "protocol/messages.h"

namespace odori::protocol {

/// A score.submit frame in its plain shape, read without a JSON tree: exactly the message the
/// general reader makes of it. The plain shape is one object whose fields are score.submit's,
/// each once, every string printable ASCII without escapes, the scores an object of distinct
/// criteria with plain integers, everything valid. Anything else (another type, an escape, a
/// duplicate, a field the message lacks or does not have, a value out of range) gives nullopt,
/// and the general reader answers it, with its error if there is one.
std::optional<ScoreSubmit> ReadPlainScoreSubmit(std::string_view frame);

}  // namespace odori::protocol
