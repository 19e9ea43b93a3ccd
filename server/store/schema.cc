// The database's schema, one migration per version. Append only: entry i brings a database
// from user_version i to i + 1.
#include "server/store/schema.h"

#include <iterator>

namespace odori::store {
namespace {

const char* const kMigrations[] = {
    // 1: memory dance spaces.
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
    // 2: evolutionary sessions, their journal, raw scores and invitations.
    R"sql(
CREATE TABLE session (
  id         TEXT PRIMARY KEY,
  space      TEXT NOT NULL,
  config     TEXT NOT NULL,  -- JSON: what the operator asked for
  created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
) WITHOUT ROWID;
-- Every command that changed a session, in order, with the state digest after it.
CREATE TABLE session_command (
  session  TEXT NOT NULL REFERENCES session(id),
  ordinal  INTEGER NOT NULL,
  command  TEXT NOT NULL,     -- JSON
  last_seq INTEGER NOT NULL,  -- the session's last event seq after it
  digest   TEXT NOT NULL,     -- 16 hex digits
  at       TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  PRIMARY KEY (session, ordinal)
) WITHOUT ROWID;
CREATE TABLE session_event (
  session   TEXT NOT NULL REFERENCES session(id),
  seq       INTEGER NOT NULL,
  name      TEXT NOT NULL,
  data      TEXT NOT NULL,  -- JSON object
  evaluator TEXT NOT NULL,  -- '' when everyone in the session receives it
  PRIMARY KEY (session, seq)
) WITHOUT ROWID;
CREATE TABLE score (
  session    TEXT NOT NULL REFERENCES session(id),
  generation INTEGER NOT NULL,
  score_id   TEXT NOT NULL,
  evaluator  TEXT NOT NULL,
  candidate  TEXT NOT NULL,
  scores     TEXT NOT NULL,  -- JSON object: criterion -> integer
  comment    TEXT NOT NULL,
  at         TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  PRIMARY KEY (session, generation, score_id)
) WITHOUT ROWID;
CREATE TABLE invitation (
  id         TEXT PRIMARY KEY,
  session    TEXT NOT NULL REFERENCES session(id),
  name       TEXT NOT NULL,
  token_hash TEXT NOT NULL UNIQUE,  -- SHA-256, hex; the token itself is never stored
  created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  revoked_at TEXT
) WITHOUT ROWID;
)sql",
    // 3: raw scores in the order they were committed. Keyed by client score ids, every score
    // landed on a page of its own, so that a commit of n scores wrote n pages; appended, they
    // share the last one. (Resent score ids are answered by the session, which keeps them.)
    // session_event was never written: events follow from the journal.
    R"sql(
CREATE TABLE score_log (
  session    TEXT NOT NULL REFERENCES session(id),
  generation INTEGER NOT NULL,
  score_id   TEXT NOT NULL,
  evaluator  TEXT NOT NULL,
  candidate  TEXT NOT NULL,
  scores     TEXT NOT NULL,  -- JSON object: criterion -> integer
  comment    TEXT NOT NULL,
  at         TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
INSERT INTO score_log (session, generation, score_id, evaluator, candidate, scores, comment, at)
  SELECT session, generation, score_id, evaluator, candidate, scores, comment, at FROM score
  ORDER BY session, at, generation, score_id;
DROP TABLE score;
ALTER TABLE score_log RENAME TO score;
CREATE INDEX score_of_session ON score (session);
DROP TABLE session_event;
)sql",
    // 4: each score is stored once, as its command in the journal (the same transaction has
    // always written both, so the journal holds every row dropped here); the export reads it
    // from there. Two inserts per score had been a third of the server's work per score.
    R"sql(
DROP TABLE score;
)sql",
    // 5: what reading a demonstration changed or left out, kept with it as provenance: the
    // values of each joint clamped onto the robot's limit or the space's domain (how many, how
    // far the farthest lay past), the joints the robot lacks, and notes (a Choregraphe timeline
    // nothing plays). Older demonstrations had none of these.
    R"sql(
CREATE TABLE demonstration_clamp (
  space_id         INTEGER NOT NULL,
  demonstration_id INTEGER NOT NULL,
  pos              INTEGER NOT NULL,  -- order within the demonstration's report
  joint            TEXT NOT NULL,
  unit             TEXT NOT NULL CHECK (unit IN ('deg', 'percent')),
  clamped          INTEGER NOT NULL,  -- values moved onto a bound
  total            INTEGER NOT NULL,  -- values the demonstration gave the joint
  largest_excess   REAL NOT NULL,     -- past the bound, in unit
  PRIMARY KEY (space_id, demonstration_id, pos),
  FOREIGN KEY (space_id, demonstration_id) REFERENCES demonstration(space_id, id)
) WITHOUT ROWID;
ALTER TABLE demonstration ADD COLUMN skipped_joints TEXT NOT NULL DEFAULT '[]';  -- JSON array
ALTER TABLE demonstration ADD COLUMN notes TEXT NOT NULL DEFAULT '[]';           -- JSON array
)sql",
};

}  // namespace

std::span<const char* const> Migrations() { return kMigrations; }

}  // namespace odori::store
