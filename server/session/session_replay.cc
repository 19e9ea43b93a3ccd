#include "server/session/session_replay.h"

namespace odori::session {

std::string Describe(const Command& command) {
  if (std::holds_alternative<StartCommand>(command)) return "start";
  if (std::holds_alternative<PauseCommand>(command)) return "pause";
  if (std::holds_alternative<ResumeCommand>(command)) return "resume";
  if (std::holds_alternative<CloseCommand>(command)) return "close";
  if (const auto* j = std::get_if<JoinCommand>(&command)) return "join " + j->evaluator;
  if (const auto* r = std::get_if<RevokeCommand>(&command)) return "revoke " + r->evaluator;
  if (const auto* c = std::get_if<RoutinesCheckedCommand>(&command))
    return "routines checked in generation " + std::to_string(c->generation);
  if (const auto* c = std::get_if<MachineLearnedCommand>(&command))
    return "machine learned generation " + std::to_string(c->generation);
  const auto& s = std::get<ScoreCommand>(command);
  return "score " + s.evaluator + "/" + s.score.candidate + " (" + s.score.score_id + ")";
}

Result<Replayed> Replay(const StoredSession& stored, const space::DanceSpace& space,
                        CandidateScreen screen, std::shared_ptr<MachineScorer> scorer) {
  const std::string where = "session " + stored.id;
  auto engine =
      SessionEngine::Create(stored.id, space, stored.config, std::move(screen), std::move(scorer));
  if (!engine.ok())
    return Fail(where,
                "cannot be re-created: " + engine.error().where + ": " + engine.error().message);
  Replayed out{std::move(*engine), {}};
  for (const JournalEntry& e : stored.commands) {
    const std::string at =
        "command " + std::to_string(e.ordinal) + " (" + Describe(e.command) + ")";
    auto outcome = Apply(out.engine, e.command);
    if (const auto* refusal = std::get_if<Refusal>(&outcome))
      return Fail(where, at + " is refused on replay: " + refusal->message);
    for (SessionEvent& ev : std::get<std::vector<SessionEvent>>(outcome))
      out.events.push_back(std::move(ev));
    if (out.engine.last_seq() != e.last_seq)
      return Fail(where, at + " diverges: it leaves event seq " +
                             std::to_string(out.engine.last_seq()) + ", the journal recorded " +
                             std::to_string(e.last_seq));
    if (out.engine.Digest() != e.digest)
      return Fail(where, at + " diverges: state digest " + DigestText(out.engine.Digest()) +
                             ", the journal recorded " + DigestText(e.digest));
  }
  return out;
}

}  // namespace odori::session
