#include "server/service/event_fanout.h"

#include "protocol/codec.h"

namespace odori::service {

bool Visible(const ClientLink& link, const session::SessionEvent& event) {
  return event.evaluator.empty() || link.principal.role == Role::kOperator ||
         link.principal.evaluator == event.evaluator;
}

void Deliver(ClientLink& link, const std::string& session, const session::SessionEvent& event) {
  link.Send(protocol::Serialize(protocol::Event{session, event.seq, event.name, event.data_json}));
}

void Subscribers::Add(const std::shared_ptr<ClientLink>& link) {
  if (link->principal.role == Role::kOperator)
    operators_.push_back(link);
  else
    evaluators_[link->principal.evaluator].push_back(link);
}

void Subscribers::Remove(const ClientLink* link) {
  auto gone = [&](const std::weak_ptr<ClientLink>& w) {
    auto l = w.lock();
    return !l || l.get() == link;
  };
  std::erase_if(operators_, gone);
  if (auto it = evaluators_.find(link->principal.evaluator); it != evaluators_.end()) {
    std::erase_if(it->second, gone);
    if (it->second.empty()) evaluators_.erase(it);
  }
}

}  // namespace odori::service
