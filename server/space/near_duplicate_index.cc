#include "server/space/near_duplicate_index.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace odori::space {
namespace {

constexpr std::size_t kBuffer = 64;  // rows scanned linearly before they join a tree
constexpr std::uint32_t kLeafSize = 12;
constexpr std::uint32_t kSpreadSample = 64;  // rows looked at to choose a split dimension
constexpr std::size_t kMaxFocusedDims = 4;   // 3^4 = 81 cells a query at most

}  // namespace

bool NaiveDuplicateScan::AnyWithin(std::span<const double> q) const {
  for (std::uint32_t r : rows_)
    if (Within(row(r), q)) return true;
  return false;
}

KdForestIndex::KdForestIndex(const std::vector<double>& values, int dim, double radius)
    : NearDuplicateFinder(values, dim, radius) {
  buffer_.reserve(kBuffer);
}

void KdForestIndex::Add(std::uint32_t r) {
  focused_ = false;
  buffer_.push_back(r);
  ++size_;
  if (buffer_.size() < kBuffer) return;
  // Carry the full buffer up through the occupied levels, like incrementing a binary counter.
  Tree carry;
  carry.rows.swap(buffer_);
  buffer_.reserve(kBuffer);
  std::size_t level = 0;
  for (; level < levels_.size() && !levels_[level].rows.empty(); ++level) {
    carry.rows.insert(carry.rows.end(), levels_[level].rows.begin(), levels_[level].rows.end());
    levels_[level] = Tree{};
  }
  if (level == levels_.size()) levels_.emplace_back();
  Build(&carry);
  levels_[level] = std::move(carry);
}

void KdForestIndex::Build(Tree* tree) {
  tree->nodes.clear();
  tree->nodes.reserve(2 * tree->rows.size() / kLeafSize + 2);
  std::vector<double> lo(dim_), hi(dim_);
  BuildNode(tree, 0, static_cast<std::uint32_t>(tree->rows.size()), &lo, &hi);
}

std::uint32_t KdForestIndex::BuildNode(Tree* tree, std::uint32_t begin, std::uint32_t end,
                                       std::vector<double>* lo, std::vector<double>* hi) {
  const auto self = static_cast<std::uint32_t>(tree->nodes.size());
  tree->nodes.push_back(Node{0.0, -1, begin, end, 0});
  if (end - begin <= kLeafSize) return self;

  // Split on the dimension of largest spread, estimated on an even sample of the rows (building
  // dominates insertion cost); identical points stay in one leaf.
  std::fill(lo->begin(), lo->end(), std::numeric_limits<double>::infinity());
  std::fill(hi->begin(), hi->end(), -std::numeric_limits<double>::infinity());
  const std::uint32_t stride = std::max<std::uint32_t>(1, (end - begin) / kSpreadSample);
  for (std::uint32_t i = begin; i < end; i += stride) {
    const double* p = row(tree->rows[i]);
    for (int d = 0; d < dim_; ++d) {
      (*lo)[d] = std::min((*lo)[d], p[d]);
      (*hi)[d] = std::max((*hi)[d], p[d]);
    }
  }
  int best = 0;
  for (int d = 1; d < dim_; ++d)
    if ((*hi)[d] - (*lo)[d] > (*hi)[best] - (*lo)[best]) best = d;
  if ((*hi)[best] - (*lo)[best] <= 0.0) {
    // The sample saw no spread; check every row before calling the node a leaf.
    for (std::uint32_t i = begin; i < end; ++i) {
      const double* p = row(tree->rows[i]);
      for (int d = 0; d < dim_; ++d) {
        (*lo)[d] = std::min((*lo)[d], p[d]);
        (*hi)[d] = std::max((*hi)[d], p[d]);
      }
    }
    for (int d = 0; d < dim_; ++d)
      if ((*hi)[d] - (*lo)[d] > (*hi)[best] - (*lo)[best]) best = d;
    if ((*hi)[best] - (*lo)[best] <= 0.0) return self;
  }

  const std::uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(tree->rows.begin() + begin, tree->rows.begin() + mid, tree->rows.begin() + end,
                   [&](std::uint32_t a, std::uint32_t b) { return row(a)[best] < row(b)[best]; });
  // Rows before mid are <= split, rows from mid on are >= split.
  const double split = row(tree->rows[mid])[best];
  BuildNode(tree, begin, mid, lo, hi);
  const std::uint32_t right = BuildNode(tree, mid, end, lo, hi);
  Node& node = tree->nodes[self];
  node.split = split;
  node.dim = best;
  node.right = right;
  return self;
}

template <class Leaf>
bool KdForestIndex::VisitNear(const Tree& tree, std::span<const double> q, bool skip_free,
                              Leaf&& leaf) const {
  const double radius = std::sqrt(radius_sq_);
  std::uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = tree.nodes[stack[--top]];
    if (node.dim < 0) {
      for (std::uint32_t i = node.begin; i < node.end; ++i)
        if (leaf(tree.rows[i])) return true;
      continue;
    }
    const auto self = static_cast<std::uint32_t>(&node - tree.nodes.data());
    // A left row p has p <= split, so |q - p| >= q - split; a right row the mirror. A free
    // dimension does not constrain: both sides may hold rows of interest.
    const double diff = skip_free && is_free_[node.dim] ? 0.0 : q[node.dim] - node.split;
    if (diff < radius) stack[top++] = self + 1;
    if (-diff < radius) stack[top++] = node.right;
  }
  return false;
}

bool KdForestIndex::TreeAnyWithin(const Tree& tree, std::span<const double> q) const {
  return VisitNear(tree, q, false, [&](std::uint32_t r) { return Within(row(r), q); });
}

void KdForestIndex::TreeCollect(const Tree& tree, std::span<const double> q,
                                std::vector<std::uint32_t>* out) const {
  VisitNear(tree, q, true, [&](std::uint32_t r) {
    if (OutsideFreeWithin(row(r), q)) out->push_back(r);
    return false;
  });
}

bool KdForestIndex::OutsideFreeWithin(const double* p, std::span<const double> q) const {
  double sum = 0.0;
  for (int i = 0; i < dim_; ++i) {
    if (is_free_[i]) continue;
    const double d = p[i] - q[i];
    sum += d * d;
    if (sum >= radius_sq_) return false;
  }
  return true;
}

std::uint64_t KdForestIndex::CellKey(const double* p, const std::int64_t* offset) const {
  const double side = std::sqrt(radius_sq_);
  std::uint64_t h = 1469598103934665603ULL;
  for (std::size_t i = 0; i < free_dims_.size(); ++i) {
    const auto cell = static_cast<std::int64_t>(std::floor(p[free_dims_[i]] / side)) + offset[i];
    h = (h ^ static_cast<std::uint64_t>(cell)) * 0x9E3779B97F4A7C15ULL;
    h ^= h >> 29;
  }
  return h;
}

void KdForestIndex::FocusBatch(std::span<const double> anchor, std::span<const int> free_dims) {
  focused_ = false;
  if (free_dims.empty() || free_dims.size() > kMaxFocusedDims ||
      free_dims.size() >= static_cast<std::size_t>(dim_))
    return;
  anchor_.assign(anchor.begin(), anchor.end());
  free_dims_.assign(free_dims.begin(), free_dims.end());
  is_free_.assign(static_cast<std::size_t>(dim_), 0);
  for (int d : free_dims_) is_free_[d] = 1;

  // Rows that could be near any query of the batch: close to the anchor outside the free dims.
  std::vector<std::uint32_t> rows;
  for (std::uint32_t r : buffer_)
    if (OutsideFreeWithin(row(r), anchor_)) rows.push_back(r);
  for (const Tree& tree : levels_)
    if (!tree.rows.empty()) TreeCollect(tree, anchor_, &rows);

  // Bucket them by their cell over the free dimensions (cells of side = radius).
  cells_.clear();
  const std::vector<std::int64_t> zero(free_dims_.size(), 0);
  for (std::uint32_t r : rows) cells_[CellKey(row(r), zero.data())].push_back(r);
  focused_ = true;
}

bool KdForestIndex::FocusedAnyWithin(std::span<const double> q) const {
  // A row nearer than the radius lies in q's cell or a neighbour in every free dimension.
  const std::size_t k = free_dims_.size();
  std::int64_t offset[kMaxFocusedDims];
  for (std::size_t i = 0; i < k; ++i) offset[i] = -1;
  while (true) {
    if (auto it = cells_.find(CellKey(q.data(), offset)); it != cells_.end())
      for (std::uint32_t r : it->second)
        if (Within(row(r), q)) return true;
    std::size_t i = 0;
    for (; i < k && offset[i] == 1; ++i) offset[i] = -1;
    if (i == k) return false;
    ++offset[i];
  }
}

bool KdForestIndex::AnyWithin(std::span<const double> q) const {
  if (focused_) {
    bool matches = true;
    for (int d = 0; d < dim_ && matches; ++d) matches = is_free_[d] || q[d] == anchor_[d];
    if (matches) return FocusedAnyWithin(q);
  }
  for (std::uint32_t r : buffer_)
    if (Within(row(r), q)) return true;
  for (const Tree& tree : levels_)
    if (!tree.rows.empty() && TreeAnyWithin(tree, q)) return true;
  return false;
}

std::unique_ptr<NearDuplicateFinder> MakeFinder(IndexKind kind, const std::vector<double>& values,
                                                int dim, double radius) {
  if (kind == IndexKind::kNaive) return std::make_unique<NaiveDuplicateScan>(values, dim, radius);
  return std::make_unique<KdForestIndex>(values, dim, radius);
}

}  // namespace odori::space
