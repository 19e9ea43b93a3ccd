#include "server/service/request_router.h"

#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>

#include "common/json_writer.h"
#include "common/utc_time.h"
#include "protocol/codec.h"
#include "server/evolve/network_scorer.h"
#include "server/service/event_fanout.h"
#include "server/service/session_views.h"
#include "server/service/tokens.h"

namespace odori::service {
namespace {

using nlohmann::json;
using protocol::ErrorCode;
using session::Command;
using session::SessionEvent;

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string_view RoleName(Role role) {
  switch (role) {
    case Role::kOperator:
      return "operator";
    case Role::kEvaluator:
      return "evaluator";
    case Role::kNone:
      break;
  }
  return "none";
}

// The protocol field an engine error is about.
std::string FieldOf(const Error& e) {
  if (e.where == "base posture") return "base";
  if (e.where.rfind("routines.", 0) == 0) return e.where;
  if (e.where == "evolving limbs" || e.where.rfind("limb ", 0) == 0) return "limbs";
  if (e.where.rfind("criteria", 0) == 0) return "criteria";
  if (e.where == "population" || e.where == "generations" || e.where == "elite")
    return e.where == "elite" ? "population" : e.where;
  return {};
}

// What an operator's session.create asks for, as the engine's configuration; the limbs by
// index in the space. The base posture and below_id are settled by the caller.
session::SessionConfig ConfigOf(const protocol::SessionCreate& m, std::vector<int> limbs) {
  session::SessionConfig config;
  config.limbs = std::move(limbs);
  config.population = m.population;
  config.generations = m.generations;
  config.seed = m.seed;
  config.criteria = m.criteria;
  config.panel = m.panel;
  config.base = m.base;
  config.practice = m.practice;
  config.balance_check = m.balance_check;
  config.reference = m.reference;
  config.repeats = m.repeats;
  config.machine.enabled = m.machine.enabled;
  config.machine.threshold = m.machine.threshold;
  config.machine.min_share = m.machine.min_share;
  config.machine.pool = m.machine.pool;
  config.machine.ahead = m.machine.ahead;
  config.machine.wait_for_learning = true;  // trained on the learning thread (ServerWork)
  config.machine.trust_like_a_rater = true;
  config.machine.vary_when_indistinct = m.machine.indistinct != "none";
  config.machine.distinct_floor = m.machine.indistinct == "vary_and_floor";
  config.machine.trust_items = m.machine.trust_items;
  config.machine.elite_by_people = m.machine.elite == "people";
  config.machine.trust_on_fitness = m.machine.trust_on == "fitness";
  config.machine.vary_first = m.machine.vary_first;
  config.machine.full_when_trusted = m.machine.full_when_trusted;
  config.machine.screen = config.machine.vary_when_indistinct ? m.machine.screen : 0;
  config.routines.enabled = m.routines.enabled;
  config.routines.length = m.routines.length;
  config.routines.tau = m.routines.tau;
  config.routines.alpha = m.routines.alpha;
  config.routines.gamma = m.routines.gamma;
  config.routines.step = m.routines.step;
  config.routines.smoothness = m.routines.smoothness;
  config.routines.warmup = m.routines.warmup;
  config.routines.check = m.routines.check;
  config.routines.fall_penalty = m.routines.fall_penalty;
  // Evaluators start on the first routine that stands.
  config.routines.show_as_checked = m.routines.enabled;
  config.routines.repeat_cost = m.routines.repeat_cost;
  config.routines.repeat_window = m.routines.repeat_window;
  config.routines.music = m.routines.music;  // its beats are the caller's to track
  return config;
}

}  // namespace

// One request being answered: exactly one reply, however many paths lead to it.
class RequestRouter::Request {
 public:
  Request(Metrics* metrics, const std::shared_ptr<ClientLink>& link, std::string id,
          std::string type, double arrived)
      : metrics_(metrics),
        link_(link),
        id_(std::move(id)),
        type_(std::move(type)),
        arrived_(arrived) {}

  [[nodiscard]] Principal who() const {
    auto link = link_.lock();
    return link ? link->principal : Principal{};
  }
  [[nodiscard]] std::shared_ptr<ClientLink> link() const { return link_.lock(); }
  [[nodiscard]] const std::string& id() const { return id_; }

  void Ok(const json& result) { OkText(result.dump()); }
  /// A result already written as a JSON object.
  void OkText(std::string result_json) {
    Send(protocol::Serialize(protocol::Result{id_, std::move(result_json)}));
  }
  void Raw(std::string frame) { Send(std::move(frame)); }
  void Fail(ErrorCode code, std::string message, std::string field = {}) {
    metrics_->ErrorReply(std::string(protocol::ErrorCodeName(code)));
    Send(
        protocol::Serialize(protocol::ErrorReply{id_, code, std::move(message), std::move(field)}));
  }
  void Refused(const session::Refusal& r) { Fail(r.code, r.message, r.field); }

 private:
  void Send(std::string frame) {
    if (replied_) return;
    replied_ = true;
    metrics_->RequestLatency(type_, Now() - arrived_);
    if (auto link = link_.lock()) link->Send(std::move(frame));
  }

  Metrics* metrics_;
  std::weak_ptr<ClientLink> link_;
  std::string id_, type_;
  double arrived_;
  bool replied_ = false;
};

// --- connections -------------------------------------------------------------------------------

void RequestRouter::OnOpen(const std::shared_ptr<ClientLink>& link) {
  link->allowance = settings_.limits.max_messages_per_second;
  link->last_message = std::chrono::steady_clock::now();
  parts_.metrics.ConnectionOpened();
}

void RequestRouter::OnClose(const std::shared_ptr<ClientLink>& link) {
  parts_.metrics.ConnectionClosed();
  for (const std::string& sid : link->sessions)
    if (LiveSession* s = parts_.host.Find(sid)) s->subscribers.Remove(link.get());
}

void RequestRouter::OnBinaryFrame(const std::shared_ptr<ClientLink>& link) {
  parts_.metrics.ErrorReply("bad_request");
  link->Send(protocol::Serialize(
      protocol::ErrorReply{"", ErrorCode::kBadRequest,
                           "binary frames are not part of the protocol; send JSON text", ""}));
}

void RequestRouter::OnOversizeFrame(const std::shared_ptr<ClientLink>& link) {
  parts_.metrics.ErrorReply("too_large");
  link->Send(protocol::Serialize(protocol::ErrorReply{
      "", ErrorCode::kTooLarge,
      "frame is larger than " + std::to_string(settings_.limits.max_frame_bytes) + " bytes", ""}));
  link->Close(1009, "frame too large");
}

void RequestRouter::OnFrame(const std::shared_ptr<ClientLink>& link, std::string_view frame) {
  if (link->closing) return;
  const double arrived = Now();
  // Token bucket: max_messages_per_second, with a burst of one second's worth.
  const auto now = std::chrono::steady_clock::now();
  const double rate = settings_.limits.max_messages_per_second;
  link->allowance =
      std::min(rate, link->allowance +
                         rate * std::chrono::duration<double>(now - link->last_message).count());
  link->last_message = now;
  auto parsed = protocol::ParseClientMessage(frame, settings_.limits);
  if (link->allowance < 1.0) {
    const std::string id = std::holds_alternative<protocol::ClientMessage>(parsed)
                               ? protocol::RequestId(std::get<protocol::ClientMessage>(parsed))
                               : std::get<protocol::Rejection>(parsed).id;
    Request r(&parts_.metrics, link, id, "rate_limited", arrived);
    r.Fail(ErrorCode::kRateLimited, "more than " +
                                        std::to_string(settings_.limits.max_messages_per_second) +
                                        " messages per second; this one was not carried out");
    return;
  }
  link->allowance -= 1.0;
  if (auto* rejection = std::get_if<protocol::Rejection>(&parsed)) {
    parts_.metrics.Message("invalid");
    parts_.metrics.ErrorReply(std::string(protocol::ErrorCodeName(rejection->code)));
    link->Send(protocol::Serialize(protocol::ToErrorReply(*rejection)));
    if (rejection->code == ErrorCode::kVersionUnsupported) {
      link->closing = true;
      link->Close(1002, "protocol version unsupported");
    }
    return;
  }
  const auto& message = std::get<protocol::ClientMessage>(parsed);
  parts_.metrics.Message(std::string(protocol::TypeName(message)));
  Dispatch(link, message, arrived);
}

void RequestRouter::Dispatch(const std::shared_ptr<ClientLink>& link,
                             const protocol::ClientMessage& message, double arrived) {
  auto r = std::make_shared<Request>(&parts_.metrics, link, protocol::RequestId(message),
                                     std::string(protocol::TypeName(message)), arrived);
  const Role role = link->principal.role;
  if (const auto* hello = std::get_if<protocol::Hello>(&message)) {
    if (role != Role::kNone)
      return r->Fail(ErrorCode::kConflict, "this connection has said hello already");
    return OnHello(r, *hello);
  }
  if (role == Role::kNone) return r->Fail(ErrorCode::kUnauthorized, "say hello with a token first");
  if (role == Role::kEvaluator) {
    // A revoked invitation stops working on connections that are already open too.
    if (parts_.invitations.IsRevoked(link->principal.evaluator)) {
      r->Fail(ErrorCode::kUnauthorized, "this invitation was revoked");
      link->closing = true;
      link->Close(1008, "invitation revoked");
      return;
    }
  }
  const bool operator_only = std::holds_alternative<protocol::SessionCreate>(message) ||
                             std::holds_alternative<protocol::SessionControl>(message) ||
                             std::holds_alternative<protocol::SessionList>(message) ||
                             std::holds_alternative<protocol::SpaceList>(message) ||
                             std::holds_alternative<protocol::InviteCreate>(message) ||
                             std::holds_alternative<protocol::InviteRevoke>(message);
  if (operator_only && role != Role::kOperator)
    return r->Fail(ErrorCode::kForbidden,
                   std::string(protocol::TypeName(message)) + " is for operators");
  std::visit(
      [&](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, protocol::SessionCreate>) OnSessionCreate(r, m);
        if constexpr (std::is_same_v<T, protocol::SessionControl>) OnSessionControl(r, m);
        if constexpr (std::is_same_v<T, protocol::SessionGet>) OnSessionGet(r, m);
        if constexpr (std::is_same_v<T, protocol::SessionList>) OnSessionList(r);
        if constexpr (std::is_same_v<T, protocol::SpaceList>) OnSpaceList(r);
        if constexpr (std::is_same_v<T, protocol::InviteCreate>) OnInviteCreate(r, m);
        if constexpr (std::is_same_v<T, protocol::InviteRevoke>) OnInviteRevoke(r, m);
        if constexpr (std::is_same_v<T, protocol::ScoreSubmit>) OnScoreSubmit(r, m);
        if constexpr (std::is_same_v<T, protocol::EventsResume>) OnEventsResume(r, m);
      },
      message);
}

// A template, so that the reply (the score's, once per score) is held by the one completion
// rather than by a function of its own.
template <class Reply>
void RequestRouter::Carry(const RequestPtr& r, LiveSession& s, Command command, Reply reply) {
  auto refusal = parts_.host.Execute(
      s, std::move(command),
      [this, r, id = s.id, reply = std::move(reply)](Result<Durable> durable) {
        if (!durable.ok()) {
          r->Fail(ErrorCode::kInternal, "the change could not be stored (" +
                                            durable.error().message + "); nothing was changed");
          // The session now serves what is durable; what it waits for starts again.
          if (LiveSession* rebuilt = parts_.host.Find(id)) parts_.work.AfterChange(*rebuilt, false);
          return;
        }
        if (durable->session)
          parts_.work.AfterChange(*durable->session, durable->generation_started);
        reply(*r);
      });
  if (refusal) r->Refused(*refusal);
}

// --- requests ----------------------------------------------------------------------------------

void RequestRouter::OnHello(const RequestPtr& r, const protocol::Hello& m) {
  auto link = r->link();
  if (!link) return;
  auto who = parts_.invitations.Authenticate(m.token);
  if (!who.ok()) {
    r->Fail(ErrorCode::kUnauthorized, "token: " + who.error().message, "token");
    link->closing = true;
    link->Close(1008, "unauthorized");
    return;
  }
  protocol::Welcome welcome;
  welcome.id = m.id;
  welcome.role = std::string(RoleName(who->role));
  welcome.server = settings_.server_name;
  welcome.limits = settings_.limits;
  if (who->role == Role::kOperator) {
    link->principal = *who;
    return r->Raw(protocol::Serialize(welcome));
  }
  welcome.session = who->session;
  welcome.evaluator = who->evaluator;
  LiveSession* s = parts_.host.Find(who->session);
  if (!s) {
    r->Fail(ErrorCode::kUnauthorized, "the invitation's session " + who->session + " is gone");
    link->closing = true;
    link->Close(1008, "unauthorized");
    return;
  }
  link->principal = *who;
  const session::Phase phase = s->engine->phase();
  if (phase == session::Phase::kClosed || phase == session::Phase::kFinished)
    return r->Raw(protocol::Serialize(welcome));  // it may still look, not join
  // Joining the panel is a journaled command (the evaluator is given candidates from now on).
  Carry(r, *s, session::JoinCommand{who->evaluator},
        [frame = protocol::Serialize(welcome)](Request& req) { req.Raw(frame); });
}

void RequestRouter::OnSessionCreate(const RequestPtr& r, const protocol::SessionCreate& m) {
  auto loaded = parts_.spaces.Named(m.space);
  if (!loaded.ok())
    return r->Fail(ErrorCode::kNotFound, "space: " + loaded.error().message, "space");
  const space::DanceSpace& ds = *(*loaded)->space;
  std::vector<int> limbs;
  for (std::size_t i = 0; i < m.limbs.size(); ++i) {
    auto it = std::find_if(ds.limbs().begin(), ds.limbs().end(),
                           [&](const space::Limb& l) { return l.name == m.limbs[i]; });
    if (it == ds.limbs().end()) {
      std::string names;
      for (const space::Limb& l : ds.limbs()) names += (names.empty() ? "" : ", ") + l.name;
      return r->Fail(ErrorCode::kBadRequest,
                     "limbs[" + std::to_string(i) + "]: space " + ds.name() + " has no limb '" +
                         m.limbs[i] + "' (it has " + names + ")",
                     "limbs[" + std::to_string(i) + "]");
    }
    limbs.push_back(static_cast<int>(it - ds.limbs().begin()));
  }
  session::SessionConfig config = ConfigOf(m, std::move(limbs));
  if (!config.base) {
    for (const space::Posture& p : ds.postures())
      if (p.demonstration != 0) {
        config.base = p.id;
        break;
      }
    if (!config.base && !ds.postures().empty()) config.base = ds.postures().front().id;
    if (!config.base)
      return r->Fail(ErrorCode::kBadRequest,
                     "space: " + ds.name() + " has no posture to start from", "space");
  }
  config.below_id = ds.next_id();
  // A song of the server's own folder, listened to now: its beats go into the journal.
  if (!config.routines.music.empty()) {
    auto song = parts_.music.Open(config.routines.music);
    if (!song.ok())
      return r->Fail(ErrorCode::kBadRequest, song.error().ToString(), "routines.music");
    config.routines.beats = (*song)->beats;
  }
  const std::string id = parts_.host.NewSessionId();
  auto screen = parts_.spaces.ScreenFor(**loaded, config);
  if (!screen.ok()) return r->Fail(ErrorCode::kInternal, screen.error().ToString());
  auto scorer = evolve::ScorerForSession(ds, (*loaded)->robot->model, config);
  if (!scorer.ok()) return r->Fail(ErrorCode::kInternal, scorer.error().ToString());
  auto engine =
      session::SessionEngine::Create(id, ds, config, std::move(*screen), std::move(*scorer));
  if (!engine.ok()) {
    const std::string field = FieldOf(engine.error());
    return r->Fail(ErrorCode::kBadRequest, engine.error().where + ": " + engine.error().message,
                   field);
  }
  auto live = std::make_unique<LiveSession>();
  live->id = id;
  live->space_name = ds.name();
  live->space = *loaded;
  live->engine = std::make_unique<session::SessionEngine>(std::move(*engine));
  if (auto link = r->link()) {
    link->sessions.insert(id);
    live->subscribers.Add(link);
  }
  parts_.host.Open(std::move(live), [this, r, id](Result<void> written) {
    if (!written.ok())
      return r->Fail(ErrorCode::kInternal,
                     "the session could not be stored (" + written.error().message + ")");
    if (LiveSession* created = parts_.host.Find(id))
      r->OkText(SessionJson(*created, r->who(), parts_.invitations));
  });
}

void RequestRouter::OnSessionControl(const RequestPtr& r, const protocol::SessionControl& m) {
  LiveSession* s = parts_.host.Find(m.session);
  if (!s) return r->Fail(ErrorCode::kNotFound, "session: no session " + m.session, "session");
  Command command;
  switch (m.action) {
    case protocol::SessionControl::Action::kStart:
      command = session::StartCommand{};
      break;
    case protocol::SessionControl::Action::kPause:
      command = session::PauseCommand{};
      break;
    case protocol::SessionControl::Action::kResume:
      command = session::ResumeCommand{};
      break;
    case protocol::SessionControl::Action::kClose:
      command = session::CloseCommand{};
      break;
  }
  Carry(r, *s, std::move(command), [this, id = s->id](Request& req) {
    if (LiveSession* live = parts_.host.Find(id))
      req.OkText(SessionJson(*live, req.who(), parts_.invitations));
  });
}

void RequestRouter::OnSessionGet(const RequestPtr& r, const protocol::SessionGet& m) {
  const Principal who = r->who();
  if (who.role == Role::kEvaluator && who.session != m.session)
    return r->Fail(ErrorCode::kForbidden, "session: this invitation is for session " + who.session,
                   "session");
  LiveSession* s = parts_.host.Find(m.session);
  if (!s) return r->Fail(ErrorCode::kNotFound, "session: no session " + m.session, "session");
  r->OkText(SessionJson(*s, who, parts_.invitations));
}

void RequestRouter::OnSpaceList(const RequestPtr& r) {
  auto list = SpaceListJson(parts_.spaces);
  if (!list.ok()) return r->Fail(ErrorCode::kInternal, list.error().message);
  r->OkText(std::move(*list));
}

void RequestRouter::OnSessionList(const RequestPtr& r) { r->OkText(SessionListJson(parts_.host)); }

void RequestRouter::OnInviteCreate(const RequestPtr& r, const protocol::InviteCreate& m) {
  if (!parts_.host.Find(m.session))
    return r->Fail(ErrorCode::kNotFound, "session: no session " + m.session, "session");
  const std::string token = NewToken();
  session::Invitation invitation{"e" + NewId(),    m.session, m.name,
                                 HashToken(token), false,     UtcTimestampNow()};
  parts_.host.StoreInvitation(invitation, [this, r, invitation, token](Result<void> written) {
    if (!written.ok())
      return r->Fail(ErrorCode::kInternal,
                     "the invitation could not be stored (" + written.error().message + ")");
    parts_.invitations.Admit(invitation);
    r->Ok({{"invite", invitation.id},
           {"session", invitation.session},
           {"name", invitation.name},
           {"token", token},
           {"url", settings_.public_url + "/?token=" + token}});
  });
}

void RequestRouter::OnInviteRevoke(const RequestPtr& r, const protocol::InviteRevoke& m) {
  LiveSession* s = parts_.host.Find(m.session);
  if (!s) return r->Fail(ErrorCode::kNotFound, "session: no session " + m.session, "session");
  if (!parts_.invitations.FindOpen(m.session, m.invite))
    return r->Fail(ErrorCode::kNotFound,
                   "invite: session " + m.session + " has no open invitation " + m.invite,
                   "invite");
  // Once durable: the token admits no one, and the evaluator's open connections end.
  auto revoked = [this, session = m.session, invite = m.invite](Request& req) {
    parts_.invitations.Revoke(invite);
    if (LiveSession* live = parts_.host.Find(session))
      live->subscribers.ForEvent(invite, [&](ClientLink& link) {
        if (link.principal.evaluator != invite) return;
        link.closing = true;
        link.Close(1008, "invitation revoked");
      });
    req.Ok({{"invite", invite}, {"session", session}, {"revoked", true}});
  };
  // A session still under way stops waiting for the evaluator: a journaled command, stored with
  // the revocation. A closed or finished one only needs the token to stop working.
  const session::Phase phase = s->engine->phase();
  if (phase != session::Phase::kClosed && phase != session::Phase::kFinished)
    return Carry(r, *s, session::RevokeCommand{m.invite}, std::move(revoked));
  parts_.host.StoreRevocation(
      m.session, m.invite, [r, revoked = std::move(revoked)](Result<void> written) mutable {
        if (!written.ok())
          return r->Fail(ErrorCode::kInternal,
                         "the revocation could not be stored (" + written.error().message + ")");
        revoked(*r);
      });
}

void RequestRouter::OnScoreSubmit(const RequestPtr& r, const protocol::ScoreSubmit& m) {
  const Principal who = r->who();
  if (who.role != Role::kEvaluator)
    return r->Fail(ErrorCode::kForbidden, "scores come from evaluators, not operators");
  if (who.session != m.session)
    return r->Fail(ErrorCode::kForbidden, "session: this invitation is for session " + who.session,
                   "session");
  LiveSession* s = parts_.host.Find(m.session);
  if (!s) return r->Fail(ErrorCode::kNotFound, "session: no session " + m.session, "session");
  std::string reply = JsonWriter()
                          .BeginObject()
                          .Key("candidate")
                          .String(m.candidate)
                          .Key("score_id")
                          .String(m.score_id)
                          .Key("session")
                          .String(m.session)
                          .EndObject()
                          .Take();
  // The journaled command is the score's only copy (the export reads it from there).
  Carry(r, *s, session::ScoreCommand{who.evaluator, m},
        [reply = std::move(reply)](Request& req) { req.OkText(reply); });
}

void RequestRouter::OnEventsResume(const RequestPtr& r, const protocol::EventsResume& m) {
  auto link = r->link();
  if (!link) return;
  const Principal& who = link->principal;
  if (who.role == Role::kEvaluator && who.session != m.session)
    return r->Fail(ErrorCode::kForbidden, "session: this invitation is for session " + who.session,
                   "session");
  LiveSession* s = parts_.host.Find(m.session);
  if (!s) return r->Fail(ErrorCode::kNotFound, "session: no session " + m.session, "session");
  if (m.after_seq > s->durable_seq)
    return r->Fail(ErrorCode::kBadRequest,
                   "after_seq: " + std::to_string(m.after_seq) +
                       " is beyond the session's last event (" + std::to_string(s->durable_seq) +
                       ")",
                   "after_seq");
  // At most half the outgoing queue per reply; the client asks again from `through`.
  const int page = std::max(1, settings_.limits.max_queued_messages / 2);
  int sent = 0;
  std::int64_t through = m.after_seq;
  while (through < s->durable_seq && sent < page) {
    const SessionEvent& e = s->events[static_cast<std::size_t>(through)];
    ++through;
    if (!Visible(*link, e)) continue;
    Deliver(*link, s->id, e);
    ++sent;
  }
  const bool more = through < s->durable_seq;
  if (!more && link->sessions.insert(s->id).second) s->subscribers.Add(link);
  r->Ok({{"session", s->id},
         {"sent", sent},
         {"through", through},
         {"last_seq", s->durable_seq},
         {"more", more}});
}

}  // namespace odori::service
