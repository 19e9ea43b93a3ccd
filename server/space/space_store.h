#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/result.h"
#include "server/space/dance_space.h"

namespace odori::space {

/// What one Save wrote.
struct SaveReport {
  std::int64_t demonstrations = 0;
  std::int64_t elements = 0;
  std::int64_t postures = 0;
  std::int64_t routines = 0;
};

/// A posture as read back by id, with the values of its elements (dance-space units, one vector
/// per limb in limb order).
struct StoredPosture {
  Posture posture;
  std::vector<std::vector<double>> values;
};

/// Persistent home of memory dance spaces. One interface so that the embedded SQLite default can
/// be joined later by a shared server database; callers never see the engine. Every method is
/// all-or-nothing: on an Error nothing was written.
class SpaceStore {
 public:
  virtual ~SpaceStore() = default;

  /// Names of the stored spaces, sorted.
  virtual Result<std::vector<std::string>> ListSpaces() = 0;
  /// Stores a new space with everything it holds. Error if the name is taken.
  virtual Result<SaveReport> CreateSpace(const DanceSpace& space) = 0;
  /// Reads a whole space. Error if it does not exist or a stored row is inconsistent.
  virtual Result<DanceSpace> LoadSpace(std::string_view name) = 0;
  /// Writes what `space` holds beyond what is stored (spaces are append-only; ids tell).
  virtual Result<SaveReport> Save(const DanceSpace& space) = 0;
  /// One posture by id with its element values; nullopt if the space has no such posture.
  virtual Result<std::optional<StoredPosture>> FindPosture(std::string_view space,
                                                           PostureId id) = 0;
  /// Stores postures of a stored space (their ids drawn from the space, their elements
  /// stored); returns how many. Error, and nothing written, if an id is taken or an element
  /// missing.
  virtual Result<std::int64_t> AddPostures(std::string_view space,
                                           std::span<const Posture> postures) = 0;
  /// Stores routines of a stored space (ids drawn from the space, of postures it holds);
  /// returns how many. Error, and nothing written, if an id or a name is taken.
  virtual Result<std::int64_t> AddRoutines(std::string_view space,
                                           std::span<const Routine> routines) = 0;
};

}  // namespace odori::space
