#include "server/service/session_host.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "server/space/sqlite_store.h"
#include "tests/server/space/test_space.h"

namespace odori::service {
namespace {

namespace fs = std::filesystem;

// A connection that keeps what it is sent.
class RecordingLink : public ClientLink {
 public:
  void Send(std::string frame) override { frames.push_back(std::move(frame)); }
  void Close(std::uint16_t, std::string) override { closed = true; }
  std::vector<std::string> frames;
  bool closed = false;
};

// A real database with the bundled space stored in it, and a host on it whose completions the
// test runs when it chooses (standing in for the service thread).
class SessionHostTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("odori-host-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    auto db = store::Database::Open(dir_ / "odori.sqlite");
    ASSERT_TRUE(db.ok()) << db.error().ToString();
    auto store = space::OpenSqliteStore(*db);
    ASSERT_TRUE(store.ok()) << store.error().ToString();
    const space::DanceSpace space = space::testing::LearnedBundledSpace();
    space_name_ = space.name();
    ASSERT_TRUE((*store)->CreateSpace(space).ok());
    OpenHost();
  }
  void TearDown() override {
    host_.reset();
    spaces_.reset();
    fs::remove_all(dir_);
  }

  void OpenHost() {
    host_.reset();
    spaces_.reset();
    auto read_db = store::Database::Open(dir_ / "odori.sqlite");
    auto write_db = store::Database::Open(dir_ / "odori.sqlite");
    ASSERT_TRUE(read_db.ok() && write_db.ok());
    auto read_spaces = space::OpenSqliteStore(*read_db);
    auto write_spaces = space::OpenSqliteStore(*write_db);
    ASSERT_TRUE(read_spaces.ok() && write_spaces.ok());
    spaces_ = std::make_unique<LoadedSpaces>(std::move(*read_spaces), robot::UrdfOptions{});
    host_ = std::make_unique<SessionHost>(*read_db, *write_db, std::move(*write_spaces), *spaces_,
                                          completions_, metrics_);
    auto recovered = host_->Recover();
    ASSERT_TRUE(recovered.ok()) << recovered.error().ToString();
  }

  // What the writer finished, run as the service thread would.
  void RunCompleted() {
    host_->Flush();
    for (;;) {
      std::vector<std::function<void()>> tasks;
      {
        std::lock_guard lock(mutex_);
        tasks.swap(posted_);
      }
      if (tasks.empty()) return;
      for (auto& task : tasks) task();
    }
  }

  // A posture session on the space's free limbs, served and stored.
  LiveSession* OpenSession(const std::shared_ptr<ClientLink>& listener) {
    auto loaded = spaces_->Named(space_name_);
    EXPECT_TRUE(loaded.ok());
    const space::DanceSpace& ds = *(*loaded)->space;
    session::SessionConfig config;
    for (std::size_t l = 0; l < ds.limbs().size(); ++l)
      if (ds.limbs()[l].constraint == space::Constraint::kFree)
        config.limbs.push_back(static_cast<int>(l));
    config.population = 4;
    config.generations = 2;
    config.seed = 5;
    config.base = ds.postures().front().id;
    config.below_id = ds.next_id();
    const std::string id = host_->NewSessionId();
    auto engine = session::SessionEngine::Create(id, ds, config);
    EXPECT_TRUE(engine.ok()) << engine.error().ToString();
    auto live = std::make_unique<LiveSession>();
    live->id = id;
    live->space_name = space_name_;
    live->space = *loaded;
    live->engine = std::make_unique<session::SessionEngine>(std::move(*engine));
    live->subscribers.Add(listener);
    std::optional<Result<void>> opened;
    host_->Open(std::move(live), [&](Result<void> r) { opened = r; });
    RunCompleted();
    EXPECT_TRUE(opened && opened->ok());
    return host_->Find(id);
  }

  // Carries out a command and waits for it to be durable; what `done` was given.
  std::optional<Result<Durable>> Durably(LiveSession& s, session::Command command) {
    std::optional<Result<Durable>> outcome;
    auto refusal =
        host_->Execute(s, std::move(command), [&](Result<Durable> d) { outcome = std::move(d); });
    EXPECT_FALSE(refusal) << refusal->message;
    RunCompleted();
    return outcome;
  }

  static std::shared_ptr<RecordingLink> Operator() {
    auto link = std::make_shared<RecordingLink>();
    link->principal.role = Role::kOperator;
    return link;
  }

  fs::path dir_;
  std::string space_name_;
  Metrics metrics_;
  std::mutex mutex_;
  std::vector<std::function<void()>> posted_;
  CompletionQueue completions_{[this](std::function<void()> task) {
    std::lock_guard lock(mutex_);
    posted_.push_back(std::move(task));
  }};
  std::unique_ptr<LoadedSpaces> spaces_;
  std::unique_ptr<SessionHost> host_;
};

TEST_F(SessionHostTest, EventsGoOutOnlyOnceDurableAndARefusalChangesNothing) {
  auto listener = Operator();
  LiveSession* s = OpenSession(listener);
  ASSERT_NE(s, nullptr);
  const std::string id = s->id;

  // Refused at once: nothing is sent, nothing journaled.
  auto refusal = host_->Execute(*s, session::PauseCommand{}, [](Result<Durable>) {
    ADD_FAILURE() << "a refused command has no completion";
  });
  ASSERT_TRUE(refusal);
  EXPECT_EQ(refusal->code, protocol::ErrorCode::kConflict);

  std::optional<Result<Durable>> outcome;
  EXPECT_FALSE(host_->Execute(*s, session::StartCommand{},
                              [&](Result<Durable> d) { outcome = std::move(d); }));
  // Carried out on the engine, but not yet durable: nobody has heard of it.
  EXPECT_GT(s->engine->last_seq(), 0);
  EXPECT_EQ(s->durable_seq, 0);
  EXPECT_TRUE(listener->frames.empty());
  RunCompleted();
  ASSERT_TRUE(outcome && outcome->ok());
  EXPECT_EQ((*outcome)->session, s);
  EXPECT_TRUE((*outcome)->generation_started);
  EXPECT_EQ(s->durable_seq, s->engine->last_seq());
  EXPECT_EQ(listener->frames.size(), static_cast<std::size_t>(s->engine->last_seq()));
  // Events naming candidates carry their pictures' URLs.
  EXPECT_NE(listener->frames.back().find("/renders/" + id + ".g0c0.png"), std::string::npos)
      << listener->frames.back();

  auto stored = host_->Stored(id);
  ASSERT_TRUE(stored.ok() && *stored);
  ASSERT_EQ((*stored)->commands.size(), 1u);  // the start; the refused pause left no trace
  EXPECT_EQ((*stored)->commands[0].digest, s->engine->Digest());
}

TEST_F(SessionHostTest, AScoreSentAgainIsDurableWithTheOriginalAndSendsNothing) {
  auto listener = Operator();
  LiveSession* s = OpenSession(listener);
  ASSERT_NE(s, nullptr);
  ASSERT_TRUE(Durably(*s, session::StartCommand{}));
  ASSERT_TRUE(Durably(*s, session::JoinCommand{"e1"}));
  protocol::ScoreSubmit score;
  score.session = s->id;
  score.candidate = s->engine->OrderOf("e1")->front();
  score.score_id = "first";
  score.scores = {{"basic feature retention", 6}, {"innovation", 4}};
  auto first = Durably(*s, session::ScoreCommand{"e1", score});
  ASSERT_TRUE(first && first->ok());
  EXPECT_EQ((*first)->session, s);
  const std::size_t frames = listener->frames.size();
  const std::uint64_t digest = s->engine->Digest();

  auto again = Durably(*s, session::ScoreCommand{"e1", score});
  ASSERT_TRUE(again && again->ok());
  EXPECT_EQ((*again)->session, nullptr);  // nothing was published
  EXPECT_EQ(listener->frames.size(), frames);
  EXPECT_EQ(s->engine->Digest(), digest);
  auto stored = host_->Stored(s->id);
  ASSERT_TRUE(stored.ok() && *stored);
  EXPECT_EQ((*stored)->commands.size(), 3u);  // start, join, the score once
}

TEST_F(SessionHostTest, AFinishedSessionLeavesItsBestPosturesAndIsServedAgainAfterARestart) {
  auto listener = Operator();
  LiveSession* s = OpenSession(listener);
  ASSERT_NE(s, nullptr);
  const std::string id = s->id;
  const std::size_t postures = s->space->space->postures().size();
  ASSERT_TRUE(Durably(*s, session::StartCommand{}));
  ASSERT_TRUE(Durably(*s, session::JoinCommand{"e1"}));
  int n = 0;
  while (s->engine->phase() == session::Phase::kRunning) {
    const std::vector<std::string> order = *s->engine->OrderOf("e1");
    for (const std::string& candidate : order) {
      protocol::ScoreSubmit score;
      score.session = id;
      score.candidate = candidate;
      score.score_id = "s" + std::to_string(n++);
      score.scores = {{"basic feature retention", 1 + n % 10}, {"innovation", 10 - n % 10}};
      auto done = Durably(*s, session::ScoreCommand{"e1", score});
      ASSERT_TRUE(done && done->ok());
    }
  }
  ASSERT_EQ(s->engine->phase(), session::Phase::kFinished);
  // The best three, in the loaded space and in the stored one.
  EXPECT_EQ(s->space->space->postures().size(), postures + 3);
  const std::uint64_t digest = s->engine->Digest();
  const std::size_t events = s->events.size();

  OpenHost();
  LiveSession* again = host_->Find(id);
  ASSERT_NE(again, nullptr);
  EXPECT_EQ(again->engine->Digest(), digest);
  EXPECT_EQ(again->events.size(), events);
  EXPECT_EQ(again->durable_seq, again->engine->last_seq());
  EXPECT_EQ(again->space->space->postures().size(), postures + 3);
  EXPECT_TRUE(host_->recovery_problems().empty());
  EXPECT_EQ(host_->NewSessionId(), "s2");
}

TEST_F(SessionHostTest, ARevocationIsJournaledWithTheInvitationsAndSurvivesARestart) {
  auto listener = Operator();
  LiveSession* s = OpenSession(listener);
  ASSERT_NE(s, nullptr);
  const std::string id = s->id;
  for (const char* who : {"e1", "e2"})
    ASSERT_TRUE(
        host_->StoreInvitationNow({who, id, who, std::string("hash-") + who, false, ""}).ok());
  ASSERT_TRUE(Durably(*s, session::StartCommand{}));
  ASSERT_TRUE(Durably(*s, session::JoinCommand{"e1"}));
  ASSERT_TRUE(Durably(*s, session::JoinCommand{"e2"}));
  int n = 0;
  const std::vector<std::string> order = *s->engine->OrderOf("e2");
  for (const std::string& candidate : order) {
    protocol::ScoreSubmit score;
    score.session = id;
    score.candidate = candidate;
    score.score_id = std::to_string(++n);
    score.scores = {{"basic feature retention", 6}, {"innovation", 4}};
    ASSERT_TRUE(Durably(*s, session::ScoreCommand{"e2", score}));
  }
  ASSERT_EQ(s->engine->generation(), 0) << "the generation waits for e1";

  auto revoked = Durably(*s, session::RevokeCommand{"e1"});
  ASSERT_TRUE(revoked && revoked->ok());
  EXPECT_TRUE((*revoked)->generation_started);
  EXPECT_EQ(s->engine->generation(), 1);
  // The invitation's record says so too, from the same write.
  auto invitations = host_->StoredInvitations();
  ASSERT_TRUE(invitations.ok());
  for (const session::Invitation& i : *invitations) EXPECT_EQ(i.revoked, i.id == "e1") << i.id;
  const std::uint64_t digest = s->engine->Digest();

  OpenHost();
  LiveSession* again = host_->Find(id);
  ASSERT_NE(again, nullptr);
  EXPECT_EQ(again->engine->Digest(), digest);
  EXPECT_EQ(again->engine->revoked(), (std::map<std::string, int>{{"e1", 0}}));
  EXPECT_FALSE(again->engine->OrderOf("e1").has_value());
}

}  // namespace
}  // namespace odori::service
