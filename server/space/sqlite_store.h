#pragma once

#include <filesystem>
#include <memory>

#include "common/result.h"
#include "server/space/space_store.h"

namespace odori::space {

/// The schema version this build writes; a database with a newer one is refused untouched.
inline constexpr int kSqliteSchemaVersion = 1;

/// Opens (creating if absent) an odori SQLite database: WAL journal, foreign keys on, schema
/// migrated to kSqliteSchemaVersion. A file that is not an SQLite database, belongs to another
/// application, is damaged, or has a newer schema gives an Error and is left as it was.
Result<std::unique_ptr<SpaceStore>> OpenSqliteStore(const std::filesystem::path& path);

}  // namespace odori::space
