// The only file that sees sqlite3: the SpaceStore interface implemented on an embedded database.
#include "server/space/sqlite_store.h"

#include <sqlite3.h>

#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <utility>

#include "server/store/sqlite_database.h"

namespace odori::space {
namespace {

using store::Statement;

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
  explicit SqliteStore(std::shared_ptr<store::Database> db)
      : db_(std::move(db)), path_(db_->path()) {}

  Result<std::vector<std::string>> ListSpaces() override {
    Statement s(db_->handle(), "SELECT name FROM space ORDER BY name");
    if (!s.ok()) return DbError("list spaces");
    std::vector<std::string> names;
    int rc;
    while ((rc = s.Step()) == SQLITE_ROW) names.push_back(s.Text(0));
    if (rc != SQLITE_DONE) return DbError("list spaces");
    return names;
  }

  Result<SaveReport> CreateSpace(const DanceSpace& space) override {
    return AfterBulkWrite(
        store::InTransaction(*db_, [&] { return CreateSpaceInTransaction(space); }));
  }

  Result<DanceSpace> LoadSpace(std::string_view name) override;

  Result<SaveReport> Save(const DanceSpace& space) override {
    return AfterBulkWrite(store::InTransaction(*db_, [&]() -> Result<SaveReport> {
      ODORI_ASSIGN_OR_RETURN(id, SpaceId(space.name()));
      return SaveInTransaction(id, space);
    }));
  }

  Result<std::optional<StoredPosture>> FindPosture(std::string_view space, PostureId id) override;

  Result<std::int64_t> AddPostures(std::string_view space,
                                   std::span<const Posture> postures) override {
    return store::InTransaction(*db_, [&]() -> Result<std::int64_t> {
      ODORI_ASSIGN_OR_RETURN(id, SpaceId(space));
      return InsertPostures(id, postures, 0);
    });
  }

  Result<std::int64_t> AddRoutines(std::string_view space,
                                   std::span<const Routine> routines) override {
    return store::InTransaction(*db_, [&]() -> Result<std::int64_t> {
      ODORI_ASSIGN_OR_RETURN(id, SpaceId(space));
      return InsertRoutines(id, routines, 0);
    });
  }

 private:
  Error DbError(const std::string& what) const { return db_->Failure(what); }

  // After a large write, fold the WAL back into the database file so that later reads are
  // memory-mapped page accesses instead of WAL lookups. Best effort: a busy reader only delays it.
  Result<SaveReport> AfterBulkWrite(Result<SaveReport> result) {
    constexpr std::int64_t kBulkRows = 10'000;
    if (result.ok() && db_->depth() == 0 && result->elements + result->postures > kBulkRows)
      sqlite3_wal_checkpoint_v2(db_->handle(), nullptr, SQLITE_CHECKPOINT_PASSIVE, nullptr,
                                nullptr);
    return result;
  }

  Result<std::int64_t> SpaceId(std::string_view name) {
    if (auto it = space_ids_.find(name); it != space_ids_.end()) return it->second;
    Statement s(db_->handle(), "SELECT id FROM space WHERE name = ?");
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
    Statement s(db_->handle(), sql.c_str());
    if (!s.ok()) return DbError("read ids");
    s.Bind(1, space_id);
    if (s.Step() != SQLITE_ROW) return DbError("read ids");
    return s.Int(0);
  }

  Result<SaveReport> CreateSpaceInTransaction(const DanceSpace& space);
  // Inserts the postures with ids above `after`; returns how many.
  Result<std::int64_t> InsertPostures(std::int64_t space_id, std::span<const Posture> postures,
                                      std::int64_t after);
  // Inserts the routines with ids above `after`; returns how many.
  Result<std::int64_t> InsertRoutines(std::int64_t space_id, std::span<const Routine> routines,
                                      std::int64_t after);
  Result<SaveReport> SaveInTransaction(std::int64_t space_id, const DanceSpace& space);

  std::shared_ptr<store::Database> db_;
  std::string path_;
  std::map<std::string, std::int64_t, std::less<>> space_ids_;
  Statement find_posture_;
};

Result<std::int64_t> SqliteStore::InsertPostures(std::int64_t space_id,
                                                 std::span<const Posture> postures,
                                                 std::int64_t after) {
  Statement posture(db_->handle(),
                    "INSERT INTO posture (space_id, id, name, aesthetic, demonstration) "
                    "VALUES (?,?,?,?,?)");
  Statement member(db_->handle(),
                   "INSERT INTO posture_element (space_id, posture_id, limb, element_id) "
                   "VALUES (?,?,?,?)");
  if (!posture.ok() || !member.ok()) return DbError("store postures");
  std::int64_t stored = 0;
  for (const Posture& p : postures) {
    if (p.id <= after) continue;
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
    ++stored;
  }
  return stored;
}

Result<SaveReport> SqliteStore::CreateSpaceInTransaction(const DanceSpace& space) {
  const SpaceDefinition& def = space.definition();
  {
    Statement s(db_->handle(), "SELECT 1 FROM space WHERE name = ?");
    if (!s.ok()) return DbError("create space");
    s.Bind(1, def.name);
    if (s.Step() == SQLITE_ROW)
      return Fail(path_, "a space named '" + def.name + "' exists already");
  }
  Statement ins(db_->handle(),
                "INSERT INTO space (name, robot_name, robot_urdf, coupling_limits) "
                "VALUES (?, ?, ?, ?)");
  if (!ins.ok()) return DbError("create space");
  ins.Bind(1, def.name)
      .Bind(2, def.robot.name)
      .Bind(3, def.robot.urdf)
      .Bind(4, def.robot.coupling_limits);
  if (ins.Step() != SQLITE_DONE) return DbError("create space");
  const std::int64_t space_id = db_->LastInsertId();

  Statement joint(
      db_->handle(),
      "INSERT INTO joint (space_id, idx, name, lower, upper, unit) VALUES (?,?,?,?,?,?)");
  if (!joint.ok()) return DbError("store joints");
  for (std::size_t i = 0; i < def.joints.size(); ++i) {
    const JointDomain& k = def.joints[i];
    joint.Bind(1, space_id).Bind(2, static_cast<std::int64_t>(i)).Bind(3, k.name);
    joint.Bind(4, k.lower).Bind(5, k.upper).Bind(6, UnitName(k.unit));
    if (joint.Step() != SQLITE_DONE) return DbError("store joints");
    joint.Reset();
  }
  Statement limb(db_->handle(),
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
  Statement demo(db_->handle(),
                 "INSERT INTO demonstration (space_id, id, name, format, source, content_hash, "
                 "pose_names, skipped_joints, notes) VALUES (?,?,?,?,?,?,?,?,?)");
  Statement clamp(db_->handle(),
                  "INSERT INTO demonstration_clamp (space_id, demonstration_id, pos, joint, unit, "
                  "clamped, total, largest_excess) VALUES (?,?,?,?,?,?,?,?)");
  if (!demo.ok() || !clamp.ok()) return DbError("store demonstrations");
  for (const DemonstrationRecord& d : space.demonstrations()) {
    if (d.id <= *max_demo) continue;
    demo.Bind(1, space_id).Bind(2, d.id).Bind(3, d.name).Bind(4, d.format).Bind(5, d.source);
    demo.Bind(6, d.content_hash).Bind(7, nlohmann::json(d.pose_names).dump());
    demo.Bind(8, nlohmann::json(d.adjustments.skipped_joints).dump());
    demo.Bind(9, nlohmann::json(d.adjustments.notes).dump());
    if (demo.Step() != SQLITE_DONE) return DbError("store demonstration '" + d.name + "'");
    demo.Reset();
    for (std::size_t c = 0; c < d.adjustments.clamped.size(); ++c) {
      const JointClamp& jc = d.adjustments.clamped[c];
      clamp.Bind(1, space_id).Bind(2, d.id).Bind(3, static_cast<std::int64_t>(c));
      clamp.Bind(4, jc.joint).Bind(5, UnitName(jc.unit)).Bind(6, jc.clamped).Bind(7, jc.values);
      clamp.Bind(8, jc.largest_excess);
      if (clamp.Step() != SQLITE_DONE) return DbError("store demonstration '" + d.name + "'");
      clamp.Reset();
    }
    ++report.demonstrations;
  }

  auto max_element = MaxId("element", space_id);
  if (!max_element.ok()) return max_element.error();
  Statement element(db_->handle(),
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
  ODORI_ASSIGN_OR_RETURN(postures, InsertPostures(space_id, space.postures(), *max_posture));
  report.postures = postures;

  auto max_routine = MaxId("routine", space_id);
  if (!max_routine.ok()) return max_routine.error();
  ODORI_ASSIGN_OR_RETURN(routines, InsertRoutines(space_id, space.routines(), *max_routine));
  report.routines = routines;
  return report;
}

Result<std::int64_t> SqliteStore::InsertRoutines(std::int64_t space_id,
                                                 std::span<const Routine> routines,
                                                 std::int64_t after) {
  Statement routine(db_->handle(),
                    "INSERT INTO routine (space_id, id, name, demonstration) VALUES (?,?,?,?)");
  Statement step(db_->handle(),
                 "INSERT INTO routine_step (space_id, routine_id, pos, posture_id, time) "
                 "VALUES (?,?,?,?,?)");
  if (!routine.ok() || !step.ok()) return DbError("store routines");
  std::int64_t added = 0;
  for (const Routine& r : routines) {
    if (r.id <= after) continue;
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
    ++added;
  }
  return added;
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
    Statement s(db_->handle(),
                "SELECT robot_name, robot_urdf, coupling_limits FROM space WHERE id = ?");
    if (!s.ok()) return DbError("load space");
    s.Bind(1, space_id);
    if (s.Step() != SQLITE_ROW) return DbError("load space");
    def.robot = RobotSource{s.Text(0), s.Text(1), s.Text(2)};
  }
  {
    Statement s(db_->handle(),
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
    Statement s(db_->handle(),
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
    // Each demonstration's clamps, by demonstration id, in report order.
    std::map<std::int64_t, std::vector<JointClamp>> clamps;
    Statement c(db_->handle(),
                "SELECT demonstration_id, joint, unit, clamped, total, largest_excess FROM "
                "demonstration_clamp WHERE space_id = ? ORDER BY demonstration_id, pos");
    if (!c.ok()) return DbError("load demonstrations");
    c.Bind(1, space_id);
    while (c.Step() == SQLITE_ROW) {
      auto unit = ParseUnit(c.Text(2));
      if (!unit)
        return Fail(where, "demonstration " + std::to_string(c.Int(0)) +
                               " has a clamp in unknown unit '" + c.Text(2) + "'");
      clamps[c.Int(0)].push_back({c.Text(1), *unit, c.Int(3), c.Int(4), c.Real(5)});
    }
    Statement s(db_->handle(),
                "SELECT id, name, format, source, content_hash, pose_names, skipped_joints, notes "
                "FROM demonstration WHERE space_id = ? ORDER BY id");
    if (!s.ok()) return DbError("load demonstrations");
    s.Bind(1, space_id);
    while (s.Step() == SQLITE_ROW) {
      DemonstrationRecord d{s.Int(0), s.Text(1), s.Text(2), s.Text(3), s.Text(4), {}, {}};
      try {
        d.pose_names = nlohmann::json::parse(s.Text(5)).get<std::vector<std::string>>();
        d.adjustments.skipped_joints =
            nlohmann::json::parse(s.Text(6)).get<std::vector<std::string>>();
        d.adjustments.notes = nlohmann::json::parse(s.Text(7)).get<std::vector<std::string>>();
      } catch (const nlohmann::json::exception&) {
        return Fail(where, "demonstration " + std::to_string(d.id) +
                               " has unreadable pose names, skipped joints or notes");
      }
      if (auto it = clamps.find(d.id); it != clamps.end()) d.adjustments.clamped = it->second;
      space.AddDemonstration(std::move(d));
    }
  }
  {
    Statement s(db_->handle(),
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
    Statement s(db_->handle(),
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
    Statement s(db_->handle(),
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
        Statement(db_->handle(),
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

}  // namespace

Result<std::unique_ptr<SpaceStore>> OpenSqliteStore(std::shared_ptr<store::Database> db) {
  return std::unique_ptr<SpaceStore>(std::make_unique<SqliteStore>(std::move(db)));
}

Result<std::unique_ptr<SpaceStore>> OpenSqliteStore(const std::filesystem::path& path) {
  ODORI_ASSIGN_OR_RETURN(db, store::Database::Open(path));
  return OpenSqliteStore(std::move(db));
}

}  // namespace odori::space
