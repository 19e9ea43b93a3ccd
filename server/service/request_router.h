#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "protocol/messages.h"
#include "server/service/client_link.h"
#include "server/service/invitations.h"
#include "server/service/loaded_spaces.h"
#include "server/service/metrics.h"
#include "server/service/music_library.h"
#include "server/service/server_work.h"
#include "server/service/session_host.h"
#include "server/session/session_command.h"

namespace odori::service {

/// The protocol's requests (docs/PROTOCOL.md) as connections send them: each frame read
/// (within the connection's rate limit), its sender authenticated and allowed, and the request
/// carried out, answered with exactly one reply; a change to a session is answered only once
/// it is durable. Service thread only.
class RequestRouter {
 public:
  struct Settings {
    protocol::Limits limits;
    std::string server_name;
    std::string public_url;  ///< evaluator URLs start with it
  };
  /// What it carries requests out on; each outlives it.
  struct Parts {
    Invitations& invitations;
    SessionHost& host;
    LoadedSpaces& spaces;
    ServerWork& work;
    Metrics& metrics;
    MusicLibrary& music;  ///< the songs a routine session may dance to
  };
  RequestRouter(Settings settings, Parts parts) : settings_(std::move(settings)), parts_(parts) {}

  void OnOpen(const std::shared_ptr<ClientLink>& link);
  /// One text frame: a request, or something answered with the protocol error it is.
  void OnFrame(const std::shared_ptr<ClientLink>& link, std::string_view frame);
  void OnBinaryFrame(const std::shared_ptr<ClientLink>& link);
  /// A frame larger than the transport would read: answered, then the connection is closed.
  void OnOversizeFrame(const std::shared_ptr<ClientLink>& link);
  void OnClose(const std::shared_ptr<ClientLink>& link);

 private:
  class Request;
  using RequestPtr = std::shared_ptr<Request>;

  void Dispatch(const std::shared_ptr<ClientLink>& link, const protocol::ClientMessage& message,
                double arrived);
  void OnHello(const RequestPtr& r, const protocol::Hello& m);
  void OnSessionCreate(const RequestPtr& r, const protocol::SessionCreate& m);
  void OnSessionControl(const RequestPtr& r, const protocol::SessionControl& m);
  void OnSessionGet(const RequestPtr& r, const protocol::SessionGet& m);
  void OnSessionList(const RequestPtr& r);
  void OnSpaceList(const RequestPtr& r);
  void OnInviteCreate(const RequestPtr& r, const protocol::InviteCreate& m);
  void OnInviteRevoke(const RequestPtr& r, const protocol::InviteRevoke& m);
  void OnScoreSubmit(const RequestPtr& r, const protocol::ScoreSubmit& m);
  void OnEventsResume(const RequestPtr& r, const protocol::EventsResume& m);
  /// Carries out a command on the session for `r`: a refusal is its reply; otherwise, once the
  /// change is durable, the server's own work for the session starts and `reply(Request&)`
  /// answers (a change that could not be stored is answered as an internal error).
  template <class Reply>
  void Carry(const RequestPtr& r, LiveSession& session, session::Command command, Reply reply);

  Settings settings_;
  Parts parts_;
};

}  // namespace odori::service
