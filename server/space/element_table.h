#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace odori::space {

using ElementId = std::int64_t;

/// How an element entered the space.
enum class Origin : std::uint8_t { kLearned = 0, kImagined = 1 };

/// One joint an imagined element changed from its parent, and by how much (dance-space units).
struct JointChange {
  std::int32_t joint = 0;  ///< position of the joint within its limb
  double delta = 0.0;

  bool operator==(const JointChange&) const = default;
};

/// An element with its provenance, as handed out by ElementTable::Get.
struct DanceElement {
  ElementId id = 0;
  std::vector<double> values;  ///< one per limb joint, dance-space units
  Origin origin = Origin::kLearned;
  /// Learned: the demonstration id and the pose index within it.
  std::int64_t demonstration = 0;
  std::int32_t pose = -1;
  /// Imagined: the parent element and the joints changed.
  ElementId parent = 0;
  std::vector<JointChange> changes;
};

/// DA_i stored by columns: the values of all elements of one limb in one contiguous array, so
/// that millions of imagined elements cost little more than their numbers. Rows are appended in
/// increasing id order; an id is found by binary search.
class ElementTable {
 public:
  explicit ElementTable(int dim) : dim_(dim) {}

  [[nodiscard]] int dim() const { return dim_; }
  [[nodiscard]] std::size_t size() const { return ids_.size(); }
  [[nodiscard]] bool empty() const { return ids_.empty(); }

  [[nodiscard]] ElementId id(std::size_t row) const { return ids_[row]; }
  [[nodiscard]] std::span<const double> values(std::size_t row) const {
    return {values_.data() + row * static_cast<std::size_t>(dim_), static_cast<std::size_t>(dim_)};
  }
  [[nodiscard]] Origin origin(std::size_t row) const { return origins_[row]; }
  /// Learned: demonstration id. Imagined: parent element id.
  [[nodiscard]] std::int64_t source(std::size_t row) const { return sources_[row]; }
  /// Learned: pose index within the demonstration. Imagined: -1.
  [[nodiscard]] std::int32_t pose(std::size_t row) const { return poses_[row]; }
  [[nodiscard]] std::span<const JointChange> changes(std::size_t row) const;

  /// All values, row-major: the storage the duplicate index reads.
  [[nodiscard]] const std::vector<double>& all_values() const { return values_; }

  /// Row of an id, or -1.
  [[nodiscard]] std::int64_t FindRow(ElementId id) const;
  /// First row whose id is greater than `id` (size() if none): what a store has not yet written.
  [[nodiscard]] std::size_t FirstRowAfter(ElementId id) const;

  [[nodiscard]] DanceElement Get(std::size_t row) const;

  /// Appends rows. Precondition (checked): values.size() == dim() and id above every stored id.
  void AppendLearned(ElementId id, std::span<const double> values, std::int64_t demonstration,
                     std::int32_t pose);
  void AppendImagined(ElementId id, std::span<const double> values, ElementId parent,
                      std::span<const JointChange> changes);
  void Append(const DanceElement& e);
  void Reserve(std::size_t rows);
  /// Drops every row from `rows` on (rows <= size()).
  void Truncate(std::size_t rows);

 private:
  void AppendRow(ElementId id, std::span<const double> values);

  int dim_;
  std::vector<ElementId> ids_;
  std::vector<double> values_;
  std::vector<Origin> origins_;
  std::vector<std::int64_t> sources_;
  std::vector<std::int32_t> poses_;
  std::vector<std::uint32_t>
      change_end_;  // changes_[change_end_[r-1] .. change_end_[r]) are row r's
  std::vector<JointChange> changes_;
};

}  // namespace odori::space
