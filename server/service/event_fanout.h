#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "server/service/client_link.h"
#include "server/session/session_engine.h"

namespace odori::service {

/// Whether a connection may see an event: operators see everything, an evaluator the events
/// for everyone and its own.
bool Visible(const ClientLink& link, const session::SessionEvent& event);

/// Sends one of `session`'s events to a connection, as the protocol's event message.
void Deliver(ClientLink& link, const std::string& session, const session::SessionEvent& event);

/// The connections listening to one session: operators hear everything, an evaluator its share,
/// so that an event naming one evaluator costs a lookup, not a pass over the whole panel. Keeps
/// weak references: a connection that is gone is skipped.
class Subscribers {
 public:
  void Add(const std::shared_ptr<ClientLink>& link);
  /// Forgets `link` (and any connection already gone beside it).
  void Remove(const ClientLink* link);
  /// Calls `f` for every live link that may see an event for `evaluator` ("" = everyone).
  template <class F>
  void ForEvent(const std::string& evaluator, F&& f) const {
    for (const auto& w : operators_)
      if (auto l = w.lock()) f(*l);
    if (evaluator.empty()) {
      for (const auto& [id, links] : evaluators_)
        for (const auto& w : links)
          if (auto l = w.lock()) f(*l);
    } else if (auto it = evaluators_.find(evaluator); it != evaluators_.end()) {
      for (const auto& w : it->second)
        if (auto l = w.lock()) f(*l);
    }
  }

 private:
  std::vector<std::weak_ptr<ClientLink>> operators_;
  std::map<std::string, std::vector<std::weak_ptr<ClientLink>>> evaluators_;
};

}  // namespace odori::service
