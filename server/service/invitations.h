#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "common/result.h"
#include "server/service/client_link.h"
#include "server/session/session_journal.h"

namespace odori::service {

/// Who a token admits: the operator (one token, of which only the hash is kept) or the
/// evaluator of an open invitation. Invitations are kept by their tokens' hashes; a revoked one
/// admits no one, on connections already open too. Service thread only.
class Invitations {
 public:
  explicit Invitations(std::string operator_token_hash)
      : operator_hash_(std::move(operator_token_hash)) {}

  /// The stored invitations, as the journal holds them (revoked ones included).
  void Load(std::vector<session::Invitation> stored);
  /// Error naming `token` when it is missing or admits no one (unknown or revoked).
  [[nodiscard]] Result<Principal> Authenticate(std::string_view token) const;

  /// A new invitation, stored already.
  void Admit(session::Invitation invitation);
  /// The session's open invitation with that id; null if it has none.
  [[nodiscard]] const session::Invitation* FindOpen(const std::string& session,
                                                    const std::string& invite) const;
  /// The invitation (evaluator) `invite` admits no one from now on; its revocation is stored.
  void Revoke(const std::string& invite);
  [[nodiscard]] bool IsRevoked(const std::string& evaluator) const {
    return revoked_.count(evaluator) > 0;
  }
  /// The open (not revoked) invitations to `session`, oldest first.
  [[nodiscard]] std::vector<const session::Invitation*> OpenIn(const std::string& session) const;
  /// How the operator named each evaluator invited to `session`, revoked ones included.
  [[nodiscard]] std::map<std::string, std::string> NamesIn(const std::string& session) const;

 private:
  std::string operator_hash_;
  std::map<std::string, session::Invitation> open_;  ///< by token hash, not revoked
  std::map<std::string, session::Invitation> revoked_;  ///< by evaluator id
};

}  // namespace odori::service
