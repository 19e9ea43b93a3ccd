#include "server/service/invitations.h"

#include <gtest/gtest.h>

#include "server/service/tokens.h"

namespace odori::service {
namespace {

constexpr const char* kOperator = "operator-token-0123456789";

TEST(InvitationsTest, ATokenAdmitsTheOperatorOrItsInvitationsEvaluator) {
  Invitations invitations(HashToken(kOperator));
  invitations.Load({{"e1", "s1", "Ana", HashToken("ana-token"), false, ""},
                    {"e2", "s1", "Bo", HashToken("bo-token"), true, ""}});
  auto op = invitations.Authenticate(kOperator);
  ASSERT_TRUE(op.ok());
  EXPECT_EQ(op->role, Role::kOperator);
  auto ana = invitations.Authenticate("ana-token");
  ASSERT_TRUE(ana.ok());
  EXPECT_EQ(ana->role, Role::kEvaluator);
  EXPECT_EQ(ana->session, "s1");
  EXPECT_EQ(ana->evaluator, "e1");
  EXPECT_EQ(ana->name, "Ana");
  // Revoked when stored, unknown, or missing: nobody, and the error names the token.
  for (const char* token : {"bo-token", "nobody's", ""}) {
    auto who = invitations.Authenticate(token);
    ASSERT_FALSE(who.ok()) << token;
    EXPECT_EQ(who.error().where, "token");
  }
  EXPECT_TRUE(invitations.IsRevoked("e2"));
  EXPECT_FALSE(invitations.IsRevoked("e1"));
}

TEST(InvitationsTest, ARevokedInvitationAdmitsNoOneAndLeavesTheOthers) {
  Invitations invitations(HashToken(kOperator));
  invitations.Admit({"e1", "s1", "Ana", HashToken("ana-token"), false, ""});
  invitations.Admit({"e2", "s1", "Bo", HashToken("bo-token"), false, ""});
  invitations.Admit({"e3", "s2", "Cy", HashToken("cy-token"), false, ""});
  EXPECT_EQ(invitations.NamesIn("s1"),
            (std::map<std::string, std::string>{{"e1", "Ana"}, {"e2", "Bo"}}));
  ASSERT_NE(invitations.FindOpen("s1", "e2"), nullptr);
  EXPECT_EQ(invitations.FindOpen("s2", "e2"), nullptr);  // another session's
  invitations.Revoke("e2");
  EXPECT_EQ(invitations.FindOpen("s1", "e2"), nullptr);
  EXPECT_FALSE(invitations.Authenticate("bo-token").ok());
  EXPECT_TRUE(invitations.IsRevoked("e2"));
  EXPECT_TRUE(invitations.Authenticate("ana-token").ok());
  // The operator still knows who a revoked evaluator was.
  EXPECT_EQ(invitations.NamesIn("s1"),
            (std::map<std::string, std::string>{{"e1", "Ana"}, {"e2", "Bo"}}));
}

// The dashboard's list of who is invited: a session's open invitations, oldest first however
// their tokens hash, with when each was made; revoked ones and other sessions' are not in it.
TEST(InvitationsTest, ASessionsOpenInvitationsAreListedOldestFirst) {
  Invitations invitations(HashToken(kOperator));
  invitations.Load(
      {{"e9", "s1", "Ana", HashToken("ana-token"), false, "2026-12-24T10:00:00.000Z"},
       {"e1", "s1", "Gone", HashToken("gone-token"), true, "2026-12-24T09:00:00.000Z"}});
  invitations.Admit({"e2", "s1", "Bo", HashToken("bo-token"), false, "2026-12-24T11:00:00.000Z"});
  invitations.Admit({"e3", "s2", "Cy", HashToken("cy-token"), false, "2026-12-24T08:00:00.000Z"});
  invitations.Admit({"e4", "s1", "Di", HashToken("di-token"), false, "2026-12-24T10:30:00.000Z"});
  invitations.Revoke("e4");
  std::vector<std::pair<std::string, std::string>> open;
  for (const session::Invitation* i : invitations.OpenIn("s1"))
    open.emplace_back(i->name, i->created_at);
  EXPECT_EQ(open, (std::vector<std::pair<std::string, std::string>>{
                      {"Ana", "2026-12-24T10:00:00.000Z"}, {"Bo", "2026-12-24T11:00:00.000Z"}}));
}

}  // namespace
}  // namespace odori::service
