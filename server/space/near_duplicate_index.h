#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <unordered_map>
#include <vector>

namespace odori::space {

/// Answers "is any stored point strictly closer than `radius` to q?" over rows of a row-major
/// values array it does not own (an ElementTable's storage, which may grow and reallocate).
/// With radius = 2 d_i this is Eq. 3 (Same) against a whole limb.
class NearDuplicateFinder {
 public:
  NearDuplicateFinder(const std::vector<double>& values, int dim, double radius)
      : values_(values), dim_(dim), radius_sq_(radius * radius) {}
  virtual ~NearDuplicateFinder() = default;
  NearDuplicateFinder(const NearDuplicateFinder&) = delete;
  NearDuplicateFinder& operator=(const NearDuplicateFinder&) = delete;

  /// Makes a row visible to queries. Precondition: the row's values are already stored.
  virtual void Add(std::uint32_t row) = 0;
  /// True if a visible row lies at distance < radius from q.
  [[nodiscard]] virtual bool AnyWithin(std::span<const double> q) const = 0;
  /// A hint: the coming queries equal `anchor` except in `free_dims` (imagination's batches
  /// change a few joints of one parent). A finder may prepare for them; answers stay exact, and
  /// the hint lapses at the next Add().
  virtual void FocusBatch(std::span<const double> /*anchor*/, std::span<const int> /*free_dims*/) {}
  [[nodiscard]] virtual std::size_t size() const = 0;

 protected:
  [[nodiscard]] const double* row(std::uint32_t r) const {
    return values_.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(dim_);
  }
  /// Squared distance, stopping early once it reaches radius^2.
  [[nodiscard]] bool Within(const double* p, std::span<const double> q) const {
    double sum = 0.0;
    for (int i = 0; i < dim_; ++i) {
      const double d = p[i] - q[i];
      sum += d * d;
      if (sum >= radius_sq_) return false;
    }
    return true;
  }

  const std::vector<double>& values_;
  int dim_;
  double radius_sq_;
};

/// The quadratic reference: checks every row. For tests and the benchmark's baseline.
class NaiveDuplicateScan final : public NearDuplicateFinder {
 public:
  using NearDuplicateFinder::NearDuplicateFinder;
  void Add(std::uint32_t row) override { rows_.push_back(row); }
  [[nodiscard]] bool AnyWithin(std::span<const double> q) const override;
  [[nodiscard]] std::size_t size() const override { return rows_.size(); }

 private:
  std::vector<std::uint32_t> rows_;
};

/// A k-d tree index that grows by merging: new rows wait in a small buffer; when it fills, it is
/// merged with the static trees of sizes B, 2B, 4B... like a binary counter (Bentley-Saxe), so an
/// insertion costs O(log^2 n) amortised and a query probes O(log n) balanced trees. Each tree
/// splits at the median of the dimension of largest spread (estimated on a sample).
///
/// Imagined elements share most coordinates with their parent, which defeats per-query pruning
/// (splits fall on tied values). FocusBatch() therefore collects once, with a subspace query
/// that ignores the free dimensions, every row whose distance to the anchor outside them is
/// below the radius (no other row can be near any query of the batch), and buckets those rows
/// in a grid over the free dimensions; each query then probes 3^|free| cells.
class KdForestIndex final : public NearDuplicateFinder {
 public:
  KdForestIndex(const std::vector<double>& values, int dim, double radius);
  void Add(std::uint32_t row) override;
  [[nodiscard]] bool AnyWithin(std::span<const double> q) const override;
  void FocusBatch(std::span<const double> anchor, std::span<const int> free_dims) override;
  [[nodiscard]] std::size_t size() const override { return size_; }

 private:
  struct Node {
    double split = 0.0;
    std::int32_t dim = -1;  // -1: leaf over rows [begin, end)
    std::uint32_t begin = 0;
    std::uint32_t end = 0;
    std::uint32_t right = 0;  // the left child follows its parent
  };
  struct Tree {
    std::vector<std::uint32_t> rows;
    std::vector<Node> nodes;
  };

  void Build(Tree* tree);
  std::uint32_t BuildNode(Tree* tree, std::uint32_t begin, std::uint32_t end,
                          std::vector<double>* lo, std::vector<double>* hi);
  // Visits the rows of every leaf the radius ball around q may reach (ignoring free dimensions
  // if skip_free); stops early when leaf(row) returns true, and returns whether it did.
  template <class Leaf>
  bool VisitNear(const Tree& tree, std::span<const double> q, bool skip_free, Leaf&& leaf) const;
  [[nodiscard]] bool TreeAnyWithin(const Tree& tree, std::span<const double> q) const;
  // Rows whose squared distance to q over the non-free dimensions is below radius^2.
  void TreeCollect(const Tree& tree, std::span<const double> q,
                   std::vector<std::uint32_t>* out) const;
  [[nodiscard]] bool OutsideFreeWithin(const double* p, std::span<const double> q) const;
  [[nodiscard]] std::uint64_t CellKey(const double* p, const std::int64_t* offset) const;
  [[nodiscard]] bool FocusedAnyWithin(std::span<const double> q) const;

  std::vector<Tree> levels_;  // levels_[i] holds kBuffer * 2^i rows or none
  std::vector<std::uint32_t> buffer_;
  std::size_t size_ = 0;

  // FocusBatch state: valid until the next Add().
  bool focused_ = false;
  std::vector<double> anchor_;
  std::vector<int> free_dims_;
  std::vector<char> is_free_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
};

/// Which finder imagination uses.
enum class IndexKind { kKdForest, kNaive };

std::unique_ptr<NearDuplicateFinder> MakeFinder(IndexKind kind, const std::vector<double>& values,
                                                int dim, double radius);

}  // namespace odori::space
