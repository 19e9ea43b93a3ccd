#include "server/space/element_table.h"

#include <algorithm>
#include <string>

#include "common/check.h"

namespace odori::space {

std::span<const JointChange> ElementTable::changes(std::size_t row) const {
  const std::uint32_t begin = row == 0 ? 0 : change_end_[row - 1];
  return {changes_.data() + begin, change_end_[row] - begin};
}

std::int64_t ElementTable::FindRow(ElementId id) const {
  auto it = std::lower_bound(ids_.begin(), ids_.end(), id);
  return it != ids_.end() && *it == id ? it - ids_.begin() : -1;
}

std::size_t ElementTable::FirstRowAfter(ElementId id) const {
  return static_cast<std::size_t>(std::upper_bound(ids_.begin(), ids_.end(), id) - ids_.begin());
}

DanceElement ElementTable::Get(std::size_t row) const {
  DanceElement e;
  e.id = ids_[row];
  auto v = values(row);
  e.values.assign(v.begin(), v.end());
  e.origin = origins_[row];
  if (e.origin == Origin::kLearned) {
    e.demonstration = sources_[row];
    e.pose = poses_[row];
  } else {
    e.parent = sources_[row];
    auto c = changes(row);
    e.changes.assign(c.begin(), c.end());
  }
  return e;
}

void ElementTable::AppendRow(ElementId id, std::span<const double> values) {
  ODORI_CHECK_MSG(static_cast<int>(values.size()) == dim_,
                  "element of " + std::to_string(values.size()) + " values in a limb of " +
                      std::to_string(dim_) + " joints");
  ODORI_CHECK_MSG(ids_.empty() || id > ids_.back(), "element ids must increase");
  ids_.push_back(id);
  values_.insert(values_.end(), values.begin(), values.end());
}

void ElementTable::AppendLearned(ElementId id, std::span<const double> values,
                                 std::int64_t demonstration, std::int32_t pose) {
  AppendRow(id, values);
  origins_.push_back(Origin::kLearned);
  sources_.push_back(demonstration);
  poses_.push_back(pose);
  change_end_.push_back(static_cast<std::uint32_t>(changes_.size()));
}

void ElementTable::AppendImagined(ElementId id, std::span<const double> values, ElementId parent,
                                  std::span<const JointChange> changes) {
  AppendRow(id, values);
  origins_.push_back(Origin::kImagined);
  sources_.push_back(parent);
  poses_.push_back(-1);
  changes_.insert(changes_.end(), changes.begin(), changes.end());
  change_end_.push_back(static_cast<std::uint32_t>(changes_.size()));
}

void ElementTable::Append(const DanceElement& e) {
  if (e.origin == Origin::kLearned)
    AppendLearned(e.id, e.values, e.demonstration, e.pose);
  else
    AppendImagined(e.id, e.values, e.parent, e.changes);
}

void ElementTable::Truncate(std::size_t rows) {
  ODORI_CHECK(rows <= size());
  const std::uint32_t changes = rows == 0 ? 0 : change_end_[rows - 1];
  ids_.resize(rows);
  values_.resize(rows * static_cast<std::size_t>(dim_));
  origins_.resize(rows);
  sources_.resize(rows);
  poses_.resize(rows);
  change_end_.resize(rows);
  changes_.resize(changes);
}

void ElementTable::Reserve(std::size_t rows) {
  ids_.reserve(rows);
  values_.reserve(rows * static_cast<std::size_t>(dim_));
  origins_.reserve(rows);
  sources_.reserve(rows);
  poses_.reserve(rows);
  change_end_.reserve(rows);
}

}  // namespace odori::space
