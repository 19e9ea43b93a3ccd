#pragma once

#include <vector>

#include "common/result.h"
#include "server/session/session_engine.h"
#include "server/session/session_journal.h"
#include "server/space/dance_space.h"

namespace odori::session {

/// A session re-run from its journal.
struct Replayed {
  SessionEngine engine;
  std::vector<SessionEvent> events;  ///< every event, seq i at index i - 1
};

/// Re-runs a stored session: its configuration and seed, then every journaled command in order,
/// checking after each that the state digest and the last event seq equal the recorded ones.
/// The Error names the first command that is refused or diverges, and how.
/// `screen` is the balance screen and `scorer` a fresh machine evaluator, needed when the
/// session was run with them.
Result<Replayed> Replay(const StoredSession& stored, const space::DanceSpace& space,
                        CandidateScreen screen = {},
                        std::shared_ptr<MachineScorer> scorer = nullptr);

/// The journal's name for a command ("score e1a2b3/g0c4", "start", ...), for messages.
std::string Describe(const Command& command);

}  // namespace odori::session
