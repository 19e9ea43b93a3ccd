#pragma once

#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "common/result.h"
#include "protocol/messages.h"
#include "server/session/session_engine.h"

namespace odori::session {

/// The commands that change a session, as the journal records them. Applying the same commands
/// in the same order to a session created with the same configuration gives the same state.
struct StartCommand {};
struct PauseCommand {};
struct ResumeCommand {};
struct CloseCommand {};
struct JoinCommand {
  std::string evaluator;
};
/// An evaluator's invitation revoked: the session stops waiting for it (journals written before
/// revocations were journaled have none; their revoked evaluators were waited for).
struct RevokeCommand {
  std::string evaluator;
};
struct ScoreCommand {
  std::string evaluator;
  protocol::ScoreSubmit score;  ///< its request id is not recorded
};
/// What the server saw dancing a generation's routines in physics (checked routine sessions).
struct RoutinesCheckedCommand {
  int generation = 0;
  std::vector<RoutineCheck> checks;
};
/// The machine evaluator has learned the scores up to the end of a generation. The journal
/// records only the generation: learning is deterministic, so replay learns again. The lesson
/// is what the server trained away from its thread (null: learn when applied).
struct MachineLearnedCommand {
  int generation = 0;
  std::shared_ptr<MachineScorer::Lesson> lesson;
};
using Command =
    std::variant<StartCommand, PauseCommand, ResumeCommand, CloseCommand, JoinCommand, ScoreCommand,
                 RoutinesCheckedCommand, MachineLearnedCommand, RevokeCommand>;

/// A command's journal text (a JSON object with "op") and back. Error naming what is unreadable.
std::string CommandToJson(const Command& command);
Result<Command> CommandFromJson(const std::string& text);

/// Runs a command on the engine.
std::variant<std::vector<SessionEvent>, Refusal> Apply(SessionEngine& engine,
                                                       const Command& command);

/// A session's configuration as the journal records it, and back.
std::string ConfigToJson(const SessionConfig& config);
Result<SessionConfig> ConfigFromJson(const std::string& text);

}  // namespace odori::session
