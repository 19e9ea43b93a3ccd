// The only file that sees sqlite3: the SpaceStore interface implemented on an embedded database.
#include "server/space/sqlite_store.h"

#include <sqlite3.h>

#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <utility>

namespace odori::space {
namespace {

// 'odor' : marks a file as an odori database.
constexpr int kApplicationId = 0x6f646f72;

// Migrations: entry i brings a database from user_version i to i + 1. Append only.
const char* const kMigrations[] = {
    R"sql(
CREATE TABLE space (
  id              INTEGER PRIMARY KEY,
  name            TEXT NOT NULL UNIQUE,
  robot_name      TEXT NOT NULL,
  robot_urdf      TEXT NOT NULL,
  coupling_limits TEXT NOT NULL,
  created_at      TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
CREATE TABLE joint (
  space_id INTEGER NOT NULL REFERENCES space(id),
  idx      INTEGER NOT NULL,
  name     TEXT NOT NULL,
  lower    REAL NOT NULL,
  upper    REAL NOT NULL,
  unit     TEXT NOT NULL CHECK (unit IN ('deg', 'percent')),
  PRIMARY KEY (space_id, idx)
) WITHOUT ROWID;
CREATE TABLE limb (
  space_id     INTEGER NOT NULL REFERENCES space(id),
  idx          INTEGER NOT NULL,
  name         TEXT NOT NULL,
  title        TEXT NOT NULL,
  constrained  INTEGER NOT NULL CHECK (constrained IN (0, 1)),
  neighborhood REAL NOT NULL,
  capacity     INTEGER NOT NULL,
  joints       TEXT NOT NULL,  -- JSON array of joint idx
  PRIMARY KEY (space_id, idx)
) WITHOUT ROWID;
CREATE TABLE demonstration (
  space_id     INTEGER NOT NULL REFERENCES space(id),
  id           INTEGER NOT NULL,
  name         TEXT NOT NULL,
  format       TEXT NOT NULL,
  source       TEXT NOT NULL,
  content_hash TEXT NOT NULL,
  pose_names   TEXT NOT NULL,  -- JSON array
  learned_at   TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  PRIMARY KEY (space_id, id)
) WITHOUT ROWID;
CREATE TABLE element (
  space_id      INTEGER NOT NULL REFERENCES space(id),
  id            INTEGER NOT NULL,
  limb          INTEGER NOT NULL,
  origin        INTEGER NOT NULL CHECK (origin IN (0, 1)),  -- 0 learned, 1 imagined
  demonstration INTEGER,   -- learned: where from
  pose          INTEGER,   -- learned: pose index in the demonstration
  parent        INTEGER,   -- imagined: parent element
  changes       BLOB,      -- imagined: (int32 joint, float64 delta) pairs
  value_data    BLOB NOT NULL,  -- float64 per limb joint, dance-space units
  PRIMARY KEY (space_id, id),
  FOREIGN KEY (space_id, demonstration) REFERENCES demonstration(space_id, id),
  FOREIGN KEY (space_id, parent) REFERENCES element(space_id, id)
) WITHOUT ROWID;
CREATE TABLE posture (
  space_id      INTEGER NOT NULL REFERENCES space(id),
  id            INTEGER NOT NULL,
  name          TEXT NOT NULL,
  aesthetic     REAL,
  demonstration INTEGER,
  PRIMARY KEY (space_id, id),
  FOREIGN KEY (space_id, demonstration) REFERENCES demonstration(space_id, id)
) WITHOUT ROWID;
CREATE TABLE posture_element (
  space_id   INTEGER NOT NULL,
  posture_id INTEGER NOT NULL,
  limb       INTEGER NOT NULL,
  element_id INTEGER NOT NULL,
  PRIMARY KEY (space_id, posture_id, limb),
  FOREIGN KEY (space_id, posture_id) REFERENCES posture(space_id, id),
  FOREIGN KEY (space_id, element_id) REFERENCES element(space_id, id)
) WITHOUT ROWID;
CREATE TABLE routine (
  space_id      INTEGER NOT NULL REFERENCES space(id),
  id            INTEGER NOT NULL,
  name          TEXT NOT NULL,
  demonstration INTEGER,
  PRIMARY KEY (space_id, id),
  UNIQUE (space_id, name),
  FOREIGN KEY (space_id, demonstration) REFERENCES demonstration(space_id, id)
) WITHOUT ROWID;
CREATE TABLE routine_step (
  space_id   INTEGER NOT NULL,
  routine_id INTEGER NOT NULL,
  pos        INTEGER NOT NULL,
  posture_id INTEGER NOT NULL,
  time       REAL NOT NULL,
  PRIMARY KEY (space_id, routine_id, pos),
  FOREIGN KEY (space_id, routine_id) REFERENCES routine(space_id, id),
  FOREIGN KEY (space_id, posture_id) REFERENCES posture(space_id, id)
) WITHOUT ROWID;
)sql",
};
constexpr int kNumMigrations = static_cast<int>(std::size(kMigrations));
static_assert(kNumMigrations == kSqliteSchemaVersion);

// RAII owner of a prepared statement.
class Statement {
 public:
  Statement() = default;
  Statement(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v3(db, sql, -1, SQLITE_PREPARE_PERSISTENT, &stmt_, nullptr) != SQLITE_OK)
      stmt_ = nullptr;
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(Statement&& o) noexcept : db_(o.db_), stmt_(std::exchange(o.stmt_, nullptr)) {}
  Statement& operator=(Statement&& o) noexcept {
    std::swap(db_, o.db_);
    std::swap(stmt_, o.stmt_);
    return *this;
  }

  [[nodiscard]] bool ok() const { return stmt_ != nullptr; }
  Statement& Bind(int i, std::int64_t v) {
    sqlite3_bind_int64(stmt_, i, v);
    return *this;
  }
  Statement& Bind(int i, double v) {
    sqlite3_bind_double(stmt_, i, v);
    return *this;
  }
  Statement& Bind(int i, std::string_view v) {
    sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Statement& BindBlob(int i, const void* data, std::size_t bytes) {
    sqlite3_bind_blob(stmt_, i, data, static_cast<int>(bytes), SQLITE_STATIC);
    return *this;
  }
  Statement& BindNull(int i) {
    sqlite3_bind_null(stmt_, i);
    return *this;
  }
  /// SQLITE_ROW, SQLITE_DONE or an error code.
  int Step() { return sqlite3_step(stmt_); }
  void Reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }
  [[nodiscard]] std::int64_t Int(int c) const { return sqlite3_column_int64(stmt_, c); }
  [[nodiscard]] double Real(int c) const { return sqlite3_column_double(stmt_, c); }
  [[nodiscard]] bool IsNull(int c) const { return sqlite3_column_type(stmt_, c) == SQLITE_NULL; }
  [[nodiscard]] std::string Text(int c) const {
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, c));
    return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, c))) : "";
  }
  [[nodiscard]] std::pair<const void*, std::size_t> Blob(int c) const {
    const void* p = sqlite3_column_blob(stmt_, c);
    return {p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, c))};
  }

 private:
  sqlite3* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
};

struct DbCloser {
  void operator()(sqlite3* db) const { sqlite3_close_v2(db); }
};
using DbHandle = std::unique_ptr<sqlite3, DbCloser>;

std::vector<double> DecodeValues(const std::pair<const void*, std::size_t>& blob) {
  std::vector<double> v(blob.second / sizeof(double));
  if (!v.empty()) std::memcpy(v.data(), blob.first, v.size() * sizeof(double));
  return v;
}

// Changes are stored as packed (int32 joint, float64 delta) records.
constexpr std::size_t kChangeBytes = sizeof(std::int32_t) + sizeof(double);

std::vector<unsigned char> EncodeChanges(std::span<const JointChange> changes) {
  std::vector<unsigned char> out(changes.size() * kChangeBytes);
  for (std::size_t i = 0; i < changes.size(); ++i) {
    std::memcpy(out.data() + i * kChangeBytes, &changes[i].joint, sizeof(std::int32_t));
    std::memcpy(out.data() + i * kChangeBytes + sizeof(std::int32_t), &changes[i].delta,
                sizeof(double));
  }
  return out;
}

class SqliteStore final : public SpaceStore {
 public:
  SqliteStore(DbHandle db, std::string path) : db_(std::move(db)), path_(std::move(path)) {}

  Result<std::vector<std::string>> ListSpaces() override {
    Statement s(db_.get(), "SELECT name FROM space ORDER BY name");
    if (!s.ok()) return DbError("list spaces");
    std::vector<std::string> names;
    int rc;
    while ((rc = s.Step()) == SQLITE_ROW) names.push_back(s.Text(0));
    if (rc != SQLITE_DONE) return DbError("list spaces");
    return names;
  }

  Result<SaveReport> CreateSpace(const DanceSpace& space) override {
    ODORI_TRY(Begin());
    return AfterBulkWrite(Finish(CreateSpaceInTransaction(space)));
  }

  Result<DanceSpace> LoadSpace(std::string_view name) override;

  Result<SaveReport> Save(const DanceSpace& space) override {
    ODORI_TRY(Begin());
    auto id = SpaceId(space.name());
    if (!id.ok()) {
      Rollback();
      return id.error();
    }
    return AfterBulkWrite(Finish(SaveInTransaction(*id, space)));
  }

  Result<std::optional<StoredPosture>> FindPosture(std::string_view space, PostureId id) override;

  Result<void> Exec(const char* sql, const std::string& what) {
    char* message = nullptr;
    if (sqlite3_exec(db_.get(), sql, nullptr, nullptr, &message) != SQLITE_OK) {
      std::string text = message ? message : sqlite3_errmsg(db_.get());
      sqlite3_free(message);
      return Fail(path_, what + ": " + text);
    }
    return {};
  }

 private:
  Error DbError(const std::string& what) const {
    return Fail(path_, what + ": " + sqlite3_errmsg(db_.get()));
  }
  Result<void> Begin() { return Exec("BEGIN IMMEDIATE", "begin transaction"); }
  void Rollback() { sqlite3_exec(db_.get(), "ROLLBACK", nullptr, nullptr, nullptr); }
  template <class T>
  Result<T> Finish(Result<T> result) {
    if (!result.ok()) {
      Rollback();
      return result;
    }
    if (auto c = Exec("COMMIT", "commit"); !c.ok()) {
      Rollback();
      return c.error();
    }
    return result;
  }

  // After a large write, fold the WAL back into the database file so that later reads are
  // memory-mapped page accesses instead of WAL lookups. Best effort: a busy reader only delays it.
  Result<SaveReport> AfterBulkWrite(Result<SaveReport> result) {
    constexpr std::int64_t kBulkRows = 10'000;
    if (result.ok() && result->elements + result->postures > kBulkRows)
      sqlite3_wal_checkpoint_v2(db_.get(), nullptr, SQLITE_CHECKPOINT_PASSIVE, nullptr, nullptr);
    return result;
  }

  Result<std::int64_t> SpaceId(std::string_view name) {
    if (auto it = space_ids_.find(name); it != space_ids_.end()) return it->second;
    Statement s(db_.get(), "SELECT id FROM space WHERE name = ?");
    if (!s.ok()) return DbError("find space");
    s.Bind(1, name);
    const int rc = s.Step();
    if (rc == SQLITE_DONE) return Fail(path_, "no space named '" + std::string(name) + "'");
    if (rc != SQLITE_ROW) return DbError("find space");
    space_ids_.emplace(std::string(name), s.Int(0));
    return s.Int(0);
  }

  Result<std::int64_t> MaxId(const char* table, std::int64_t space_id) {
    const std::string sql =
        std::string("SELECT coalesce(max(id), 0) FROM ") + table + " WHERE space_id = ?";
    Statement s(db_.get(), sql.c_str());
    if (!s.ok()) return DbError("read ids");
    s.Bind(1, space_id);
    if (s.Step() != SQLITE_ROW) return DbError("read ids");
    return s.Int(0);
  }

  Result<SaveReport> CreateSpaceInTransaction(const DanceSpace& space);
  Result<SaveReport> SaveInTransaction(std::int64_t space_id, const DanceSpace& space);

  DbHandle db_;
  std::string path_;
  std::map<std::string, std::int64_t, std::less<>> space_ids_;
  Statement find_posture_;
};

Result<SaveReport> SqliteStore::CreateSpaceInTransaction(const DanceSpace& space) {
  const SpaceDefinition& def = space.definition();
  {
    Statement s(db_.get(), "SELECT 1 FROM space WHERE name = ?");
    if (!s.ok()) return DbError("create space");
    s.Bind(1, def.name);
    if (s.Step() == SQLITE_ROW)
      return Fail(path_, "a space named '" + def.name + "' exists already");
  }
  Statement ins(db_.get(),
                "INSERT INTO space (name, robot_name, robot_urdf, coupling_limits) "
                "VALUES (?, ?, ?, ?)");
  if (!ins.ok()) return DbError("create space");
  ins.Bind(1, def.name)
      .Bind(2, def.robot.name)
      .Bind(3, def.robot.urdf)
      .Bind(4, def.robot.coupling_limits);
  if (ins.Step() != SQLITE_DONE) return DbError("create space");
  const std::int64_t space_id = sqlite3_last_insert_rowid(db_.get());

  Statement joint(
      db_.get(),
      "INSERT INTO joint (space_id, idx, name, lower, upper, unit) VALUES (?,?,?,?,?,?)");
  if (!joint.ok()) return DbError("store joints");
  for (std::size_t i = 0; i < def.joints.size(); ++i) {
    const JointDomain& k = def.joints[i];
    joint.Bind(1, space_id).Bind(2, static_cast<std::int64_t>(i)).Bind(3, k.name);
    joint.Bind(4, k.lower).Bind(5, k.upper).Bind(6, UnitName(k.unit));
    if (joint.Step() != SQLITE_DONE) return DbError("store joints");
    joint.Reset();
  }
  Statement limb(db_.get(),
                 "INSERT INTO limb (space_id, idx, name, title, constrained, neighborhood, "
                 "capacity, joints) VALUES (?,?,?,?,?,?,?,?)");
  if (!limb.ok()) return DbError("store limbs");
  for (std::size_t i = 0; i < def.limbs.size(); ++i) {
    const Limb& l = def.limbs[i];
    limb.Bind(1, space_id).Bind(2, static_cast<std::int64_t>(i)).Bind(3, l.name).Bind(4, l.title);
    limb.Bind(5, std::int64_t{l.constraint == Constraint::kConstrained ? 1 : 0});
    limb.Bind(6, l.neighborhood).Bind(7, l.capacity).Bind(8, nlohmann::json(l.joints).dump());
    if (limb.Step() != SQLITE_DONE) return DbError("store limbs");
    limb.Reset();
  }
  space_ids_[def.name] = space_id;
  auto saved = SaveInTransaction(space_id, space);
  if (!saved.ok()) space_ids_.erase(def.name);
  return saved;
}

Result<SaveReport> SqliteStore::SaveInTransaction(std::int64_t space_id, const DanceSpace& space) {
  SaveReport report;

  // Demonstrations first: elements and postures refer to them.
  auto max_demo = MaxId("demonstration", space_id);
  if (!max_demo.ok()) return max_demo.error();
  Statement demo(db_.get(),
                 "INSERT INTO demonstration (space_id, id, name, format, source, content_hash, "
                 "pose_names) VALUES (?,?,?,?,?,?,?)");
  if (!demo.ok()) return DbError("store demonstrations");
  for (const DemonstrationRecord& d : space.demonstrations()) {
    if (d.id <= *max_demo) continue;
    demo.Bind(1, space_id).Bind(2, d.id).Bind(3, d.name).Bind(4, d.format).Bind(5, d.source);
    demo.Bind(6, d.content_hash).Bind(7, nlohmann::json(d.pose_names).dump());
    if (demo.Step() != SQLITE_DONE) return DbError("store demonstration '" + d.name + "'");
    demo.Reset();
    ++report.demonstrations;
  }

  auto max_element = MaxId("element", space_id);
  if (!max_element.ok()) return max_element.error();
  Statement element(db_.get(),
                    "INSERT INTO element (space_id, id, limb, origin, demonstration, pose, parent, "
                    "changes, value_data) VALUES (?,?,?,?,?,?,?,?,?)");
  if (!element.ok()) return DbError("store elements");
  std::vector<unsigned char> changes;
  for (std::size_t l = 0; l < space.limbs().size(); ++l) {
    const ElementTable& t = space.elements(static_cast<int>(l));
    for (std::size_t r = t.FirstRowAfter(*max_element); r < t.size(); ++r) {
      element.Bind(1, space_id).Bind(2, t.id(r)).Bind(3, static_cast<std::int64_t>(l));
      auto values = t.values(r);
      element.BindBlob(9, values.data(), values.size() * sizeof(double));
      if (t.origin(r) == Origin::kLearned) {
        element.Bind(4, std::int64_t{0}).Bind(5, t.source(r)).Bind(6, std::int64_t{t.pose(r)});
      } else {
        changes = EncodeChanges(t.changes(r));
        element.Bind(4, std::int64_t{1}).Bind(7, t.source(r));
        element.BindBlob(8, changes.data(), changes.size());
      }
      if (element.Step() != SQLITE_DONE) return DbError("store element " + std::to_string(t.id(r)));
      element.Reset();
      ++report.elements;
    }
  }

  auto max_posture = MaxId("posture", space_id);
  if (!max_posture.ok()) return max_posture.error();
  Statement posture(db_.get(),
                    "INSERT INTO posture (space_id, id, name, aesthetic, demonstration) "
                    "VALUES (?,?,?,?,?)");
  Statement member(db_.get(),
                   "INSERT INTO posture_element (space_id, posture_id, limb, element_id) "
                   "VALUES (?,?,?,?)");
  if (!posture.ok() || !member.ok()) return DbError("store postures");
  for (const Posture& p : space.postures()) {
    if (p.id <= *max_posture) continue;
    posture.Bind(1, space_id).Bind(2, p.id).Bind(3, p.name);
    if (p.aesthetic) posture.Bind(4, *p.aesthetic);
    if (p.demonstration) posture.Bind(5, p.demonstration);
    if (posture.Step() != SQLITE_DONE) return DbError("store posture " + std::to_string(p.id));
    posture.Reset();
    for (std::size_t l = 0; l < p.elements.size(); ++l) {
      member.Bind(1, space_id).Bind(2, p.id).Bind(3, static_cast<std::int64_t>(l));
      member.Bind(4, p.elements[l]);
      if (member.Step() != SQLITE_DONE) return DbError("store posture " + std::to_string(p.id));
      member.Reset();
    }
    ++report.postures;
  }

  auto max_routine = MaxId("routine", space_id);
  if (!max_routine.ok()) return max_routine.error();
  Statement routine(db_.get(),
                    "INSERT INTO routine (space_id, id, name, demonstration) VALUES (?,?,?,?)");
  Statement step(db_.get(),
                 "INSERT INTO routine_step (space_id, routine_id, pos, posture_id, time) "
                 "VALUES (?,?,?,?,?)");
  if (!routine.ok() || !step.ok()) return DbError("store routines");
  for (const Routine& r : space.routines()) {
    if (r.id <= *max_routine) continue;
    routine.Bind(1, space_id).Bind(2, r.id).Bind(3, r.name);
    if (r.demonstration) routine.Bind(4, r.demonstration);
    if (routine.Step() != SQLITE_DONE) return DbError("store routine '" + r.name + "'");
    routine.Reset();
    for (std::size_t s = 0; s < r.steps.size(); ++s) {
      step.Bind(1, space_id).Bind(2, r.id).Bind(3, static_cast<std::int64_t>(s));
      step.Bind(4, r.steps[s].posture).Bind(5, r.steps[s].time);
      if (step.Step() != SQLITE_DONE) return DbError("store routine '" + r.name + "'");
      step.Reset();
    }
    ++report.routines;
  }
  return report;
}

Result<DanceSpace> SqliteStore::LoadSpace(std::string_view name) {
  auto id = SpaceId(name);
  if (!id.ok()) return id.error();
  const std::int64_t space_id = *id;
  const std::string where = path_ + ": space '" + std::string(name) + "'";

  // Definition: rows read back from disk are checked like any other input.
  SpaceDefinition def;
  def.name = std::string(name);
  {
    Statement s(db_.get(),
                "SELECT robot_name, robot_urdf, coupling_limits FROM space WHERE id = ?");
    if (!s.ok()) return DbError("load space");
    s.Bind(1, space_id);
    if (s.Step() != SQLITE_ROW) return DbError("load space");
    def.robot = RobotSource{s.Text(0), s.Text(1), s.Text(2)};
  }
  {
    Statement s(db_.get(),
                "SELECT idx, name, lower, upper, unit FROM joint WHERE space_id = ? ORDER BY idx");
    if (!s.ok()) return DbError("load joints");
    s.Bind(1, space_id);
    while (s.Step() == SQLITE_ROW) {
      auto unit = ParseUnit(s.Text(4));
      if (!unit || s.Int(0) != static_cast<std::int64_t>(def.joints.size()))
        return Fail(where, "joint row " + std::to_string(s.Int(0)) + " is inconsistent");
      def.joints.push_back({s.Text(1), s.Real(2), s.Real(3), *unit});
    }
  }
  {
    Statement s(db_.get(),
                "SELECT idx, name, title, constrained, neighborhood, capacity, joints FROM limb "
                "WHERE space_id = ? ORDER BY idx");
    if (!s.ok()) return DbError("load limbs");
    s.Bind(1, space_id);
    while (s.Step() == SQLITE_ROW) {
      Limb l;
      l.name = s.Text(1);
      l.title = s.Text(2);
      l.constraint = s.Int(3) ? Constraint::kConstrained : Constraint::kFree;
      l.neighborhood = s.Real(4);
      l.capacity = s.Int(5);
      try {
        l.joints = nlohmann::json::parse(s.Text(6)).get<std::vector<int>>();
      } catch (const nlohmann::json::exception&) {
        return Fail(where, "limb '" + l.name + "' has an unreadable joint list");
      }
      def.limbs.push_back(std::move(l));
    }
  }
  if (auto ok = ValidateDefinition(def); !ok.ok())
    return Fail(where + ", " + ok.error().where, ok.error().message);
  DanceSpace space(std::move(def));

  {
    Statement s(db_.get(),
                "SELECT id, name, format, source, content_hash, pose_names FROM demonstration "
                "WHERE space_id = ? ORDER BY id");
    if (!s.ok()) return DbError("load demonstrations");
    s.Bind(1, space_id);
    while (s.Step() == SQLITE_ROW) {
      DemonstrationRecord d{s.Int(0), s.Text(1), s.Text(2), s.Text(3), s.Text(4), {}};
      try {
        d.pose_names = nlohmann::json::parse(s.Text(5)).get<std::vector<std::string>>();
      } catch (const nlohmann::json::exception&) {
        return Fail(where, "demonstration " + std::to_string(d.id) + " has unreadable pose names");
      }
      space.AddDemonstration(std::move(d));
    }
  }
  {
    Statement s(db_.get(),
                "SELECT id, limb, origin, demonstration, pose, parent, changes, value_data "
                "FROM element WHERE space_id = ? ORDER BY id");
    if (!s.ok()) return DbError("load elements");
    s.Bind(1, space_id);
    std::vector<JointChange> changes;
    int rc;
    while ((rc = s.Step()) == SQLITE_ROW) {
      const std::int64_t eid = s.Int(0), limb = s.Int(1);
      const std::string ew = where + ", element " + std::to_string(eid);
      if (limb < 0 || limb >= static_cast<std::int64_t>(space.limbs().size()))
        return Fail(ew, "names limb " + std::to_string(limb) + ", which the space lacks");
      ElementTable& t = space.mutable_elements(static_cast<int>(limb));
      auto blob = s.Blob(7);
      if (blob.second != static_cast<std::size_t>(t.dim()) * sizeof(double))
        return Fail(ew, "holds " + std::to_string(blob.second) + " value bytes, expected " +
                            std::to_string(t.dim() * sizeof(double)));
      const std::vector<double> values = DecodeValues(blob);
      if (s.Int(2) == 0) {
        t.AppendLearned(eid, values, s.Int(3), static_cast<std::int32_t>(s.Int(4)));
      } else {
        auto cblob = s.Blob(6);
        if (cblob.second % kChangeBytes != 0) return Fail(ew, "has unreadable changes");
        changes.resize(cblob.second / kChangeBytes);
        const auto* bytes = static_cast<const unsigned char*>(cblob.first);
        for (std::size_t i = 0; i < changes.size(); ++i) {
          std::memcpy(&changes[i].joint, bytes + i * kChangeBytes, sizeof(std::int32_t));
          std::memcpy(&changes[i].delta, bytes + i * kChangeBytes + sizeof(std::int32_t),
                      sizeof(double));
          if (changes[i].joint < 0 || changes[i].joint >= t.dim())
            return Fail(ew, "changes a joint the limb lacks");
        }
        t.AppendImagined(eid, values, s.Int(5), changes);
      }
      space.ReserveIdsThrough(eid);
    }
    if (rc != SQLITE_DONE) return DbError("load elements");
  }
  {
    Statement s(db_.get(),
                "SELECT p.id, p.name, p.aesthetic, p.demonstration, pe.limb, pe.element_id "
                "FROM posture p JOIN posture_element pe ON pe.space_id = p.space_id AND "
                "pe.posture_id = p.id WHERE p.space_id = ? ORDER BY p.id, pe.limb");
    if (!s.ok()) return DbError("load postures");
    s.Bind(1, space_id);
    std::optional<Posture> current;
    auto flush = [&]() -> Result<void> {
      if (!current) return {};
      if (current->elements.size() != space.limbs().size())
        return Fail(where + ", posture " + std::to_string(current->id),
                    "has " + std::to_string(current->elements.size()) + " elements for " +
                        std::to_string(space.limbs().size()) + " limbs");
      space.AddPosture(std::move(*current));
      current.reset();
      return {};
    };
    while (s.Step() == SQLITE_ROW) {
      if (!current || current->id != s.Int(0)) {
        ODORI_TRY(flush());
        current = Posture{s.Int(0), s.Text(1), {}, std::nullopt, s.IsNull(3) ? 0 : s.Int(3)};
        if (!s.IsNull(2)) current->aesthetic = s.Real(2);
      }
      current->elements.push_back(s.Int(5));
    }
    ODORI_TRY(flush());
  }
  {
    Statement s(db_.get(),
                "SELECT r.id, r.name, r.demonstration, st.posture_id, st.time FROM routine r "
                "LEFT JOIN routine_step st ON st.space_id = r.space_id AND st.routine_id = r.id "
                "WHERE r.space_id = ? ORDER BY r.id, st.pos");
    if (!s.ok()) return DbError("load routines");
    s.Bind(1, space_id);
    std::optional<Routine> current;
    while (s.Step() == SQLITE_ROW) {
      if (!current || current->id != s.Int(0)) {
        if (current) space.AddRoutine(std::move(*current));
        current = Routine{s.Int(0), s.Text(1), {}, s.IsNull(2) ? 0 : s.Int(2)};
      }
      if (!s.IsNull(3)) current->steps.push_back({s.Int(3), s.Real(4)});
    }
    if (current) space.AddRoutine(std::move(*current));
  }
  return space;
}

Result<std::optional<StoredPosture>> SqliteStore::FindPosture(std::string_view space_name,
                                                              PostureId id) {
  auto space_id = SpaceId(space_name);
  if (!space_id.ok()) return space_id.error();
  if (!find_posture_.ok()) {
    // One statement: the posture row joined with its elements' values, one row per limb.
    find_posture_ =
        Statement(db_.get(),
                  "SELECT p.name, p.aesthetic, p.demonstration, pe.element_id, "
                  "e.value_data FROM posture p "
                  "JOIN posture_element pe ON pe.space_id = p.space_id AND pe.posture_id = p.id "
                  "JOIN element e ON e.space_id = pe.space_id AND e.id = pe.element_id "
                  "WHERE p.space_id = ? AND p.id = ? ORDER BY pe.limb");
    if (!find_posture_.ok()) return DbError("find posture");
  }
  Statement& p = find_posture_;
  p.Bind(1, *space_id).Bind(2, id);
  StoredPosture out;
  int rc;
  while ((rc = p.Step()) == SQLITE_ROW) {
    if (out.posture.elements.empty()) {
      out.posture.id = id;
      out.posture.name = p.Text(0);
      if (!p.IsNull(1)) out.posture.aesthetic = p.Real(1);
      out.posture.demonstration = p.IsNull(2) ? 0 : p.Int(2);
    }
    out.posture.elements.push_back(p.Int(3));
    out.values.push_back(DecodeValues(p.Blob(4)));
  }
  p.Reset();
  if (rc != SQLITE_DONE) return DbError("find posture");
  if (out.posture.elements.empty()) return std::optional<StoredPosture>{};
  return std::optional<StoredPosture>(std::move(out));
}

// Reads one integer pragma; false if the file cannot be read as a database.
bool ReadPragma(sqlite3* db, const char* pragma, int* value) {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db, pragma, -1, &s, nullptr) != SQLITE_OK) return false;
  const bool ok = sqlite3_step(s) == SQLITE_ROW;
  if (ok) *value = sqlite3_column_int(s, 0);
  sqlite3_finalize(s);
  return ok;
}

}  // namespace

Result<std::unique_ptr<SpaceStore>> OpenSqliteStore(const std::filesystem::path& path) {
  const std::string file = path.string();
  sqlite3* raw = nullptr;
  const int rc =
      sqlite3_open_v2(file.c_str(), &raw, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  DbHandle db(raw);
  if (rc != SQLITE_OK)
    return Fail(file, std::string("cannot open database: ") +
                          (raw ? sqlite3_errmsg(raw) : sqlite3_errstr(rc)));
  sqlite3_extended_result_codes(db.get(), 1);
  sqlite3_busy_timeout(db.get(), 5000);

  // Identify the file before changing anything in it.
  int app_id = 0, version = 0, tables = 0;
  if (!ReadPragma(db.get(), "PRAGMA application_id", &app_id) ||
      !ReadPragma(db.get(), "PRAGMA user_version", &version) ||
      !ReadPragma(db.get(), "SELECT count(*) FROM sqlite_schema", &tables))
    return Fail(file, std::string("not a readable odori database (") + sqlite3_errmsg(db.get()) +
                          "); the file was left untouched");
  if (tables > 0 && app_id != kApplicationId)
    return Fail(file, "not an odori database (another application's SQLite file); left untouched");
  if (version > kSqliteSchemaVersion)
    return Fail(file, "database schema version " + std::to_string(version) +
                          " is newer than this odori supports (" +
                          std::to_string(kSqliteSchemaVersion) +
                          "); upgrade odori. The file was left untouched");

  auto store = std::make_unique<SqliteStore>(std::move(db), file);
  ODORI_TRY(store->Exec("PRAGMA journal_mode = WAL", "enable WAL"));
  ODORI_TRY(store->Exec("PRAGMA foreign_keys = ON", "enable foreign keys"));
  // Reads go through the OS page cache directly, and a 64 MiB page cache holds a large space's
  // hot pages: lookups by id are memory accesses, not read() calls.
  ODORI_TRY(store->Exec("PRAGMA mmap_size = 1073741824", "enable memory-mapped reads"));
  ODORI_TRY(store->Exec("PRAGMA cache_size = -262144", "size the page cache"));
  // Migrate one version at a time, each in its own transaction.
  for (int v = version; v < kNumMigrations; ++v) {
    ODORI_TRY(store->Exec("BEGIN IMMEDIATE", "begin migration"));
    const std::string bump = "PRAGMA user_version = " + std::to_string(v + 1) +
                             "; PRAGMA application_id = " + std::to_string(kApplicationId) + ";";
    auto migrated =
        store->Exec(kMigrations[v], "migrate schema to version " + std::to_string(v + 1));
    if (migrated.ok()) migrated = store->Exec(bump.c_str(), "record schema version");
    if (!migrated.ok()) {
      (void)store->Exec("ROLLBACK", "rollback migration");
      return migrated.error();
    }
    ODORI_TRY(store->Exec("COMMIT", "commit migration"));
  }
  return std::unique_ptr<SpaceStore>(std::move(store));
}

}  // namespace odori::space
