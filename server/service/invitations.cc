#include "server/service/invitations.h"

#include <algorithm>
#include <tuple>

#include "server/service/tokens.h"

namespace odori::service {

void Invitations::Load(std::vector<session::Invitation> stored) {
  for (session::Invitation& i : stored)
    if (i.revoked)
      revoked_[i.id] = std::move(i);
    else
      open_[i.token_hash] = std::move(i);
}

Result<Principal> Invitations::Authenticate(std::string_view token) const {
  if (token.empty()) return Error{"token", "is missing"};
  const std::string hash = HashToken(token);
  if (ConstantTimeEquals(hash, operator_hash_)) return Principal{Role::kOperator, "", "", ""};
  if (auto it = open_.find(hash); it != open_.end())
    return Principal{Role::kEvaluator, it->second.session, it->second.id, it->second.name};
  return Error{"token", "admits no one (unknown or revoked)"};
}

void Invitations::Admit(session::Invitation invitation) {
  std::string hash = invitation.token_hash;
  open_[std::move(hash)] = std::move(invitation);
}

const session::Invitation* Invitations::FindOpen(const std::string& session,
                                                 const std::string& invite) const {
  auto it = std::find_if(open_.begin(), open_.end(), [&](const auto& i) {
    return i.second.id == invite && i.second.session == session;
  });
  return it == open_.end() ? nullptr : &it->second;
}

void Invitations::Revoke(const std::string& invite) {
  for (auto it = open_.begin(); it != open_.end();) {
    if (it->second.id != invite) {
      ++it;
      continue;
    }
    it->second.revoked = true;
    revoked_[invite] = std::move(it->second);
    it = open_.erase(it);
  }
  if (!revoked_.count(invite)) revoked_[invite].id = invite;
}

std::vector<const session::Invitation*> Invitations::OpenIn(const std::string& session) const {
  std::vector<const session::Invitation*> out;
  for (const auto& [hash, invitation] : open_)
    if (invitation.session == session) out.push_back(&invitation);
  // Kept by token hash: put back in the order they were made.
  std::sort(out.begin(), out.end(), [](const session::Invitation* a, const session::Invitation* b) {
    return std::tie(a->created_at, a->id) < std::tie(b->created_at, b->id);
  });
  return out;
}

std::map<std::string, std::string> Invitations::NamesIn(const std::string& session) const {
  std::map<std::string, std::string> names;
  for (const auto& [hash, invitation] : open_)
    if (invitation.session == session) names[invitation.id] = invitation.name;
  for (const auto& [id, invitation] : revoked_)
    if (invitation.session == session) names[id] = invitation.name;
  return names;
}

}  // namespace odori::service
