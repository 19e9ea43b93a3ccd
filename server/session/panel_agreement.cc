#include "server/session/panel_agreement.h"

#include <algorithm>
#include <map>

namespace odori::session {

std::optional<double> KrippendorffAlpha(const RatingTable& ratings, AlphaMetric metric) {
  // The coincidence matrix o_ck over the distinct values: each ordered pair of ratings of one
  // unit counts 1 / (m_u - 1).
  std::map<double, std::size_t> index;
  for (const auto& unit : ratings)
    for (const auto& r : unit)
      if (r) index.emplace(*r, 0);
  std::vector<double> values;
  for (auto& [value, i] : index) {
    i = values.size();
    values.push_back(value);
  }
  const std::size_t v = values.size();
  std::vector<double> o(v * v, 0.0);
  for (const auto& unit : ratings) {
    std::vector<std::size_t> present;
    for (const auto& r : unit)
      if (r) present.push_back(index.at(*r));
    const std::size_t m = present.size();
    if (m < 2) continue;
    const double weight = 1.0 / static_cast<double>(m - 1);
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t j = 0; j < m; ++j)
        if (i != j) o[present[i] * v + present[j]] += weight;
  }
  std::vector<double> n_c(v, 0.0);
  double n = 0.0;
  for (std::size_t c = 0; c < v; ++c)
    for (std::size_t k = 0; k < v; ++k) n_c[c] += o[c * v + k];
  for (double x : n_c) n += x;
  if (n <= 1.0) return std::nullopt;

  auto delta2 = [&](std::size_t c, std::size_t k) -> double {
    switch (metric) {
      case AlphaMetric::kNominal:
        return c == k ? 0.0 : 1.0;
      case AlphaMetric::kInterval:
        return (values[c] - values[k]) * (values[c] - values[k]);
      case AlphaMetric::kOrdinal: {
        const std::size_t lo = std::min(c, k), hi = std::max(c, k);
        double sum = 0.0;
        for (std::size_t g = lo; g <= hi; ++g) sum += n_c[g];
        sum -= 0.5 * (n_c[lo] + n_c[hi]);
        return sum * sum;
      }
    }
    return 0.0;
  };
  double observed = 0.0, expected = 0.0;
  for (std::size_t c = 0; c < v; ++c)
    for (std::size_t k = 0; k < v; ++k) {
      const double d = delta2(c, k);
      observed += o[c * v + k] * d;
      expected += n_c[c] * n_c[k] * d;
    }
  observed /= n;
  expected /= n * (n - 1.0);
  if (expected <= 0.0) return std::nullopt;
  return 1.0 - observed / expected;
}

std::optional<TwoWayIcc> IntraclassCorrelation(const std::vector<std::vector<double>>& ratings) {
  const std::size_t n = ratings.size();
  if (n < 2) return std::nullopt;
  const std::size_t k = ratings.front().size();
  if (k < 2) return std::nullopt;
  for (const auto& row : ratings)
    if (row.size() != k) return std::nullopt;
  // Two-way ANOVA sums of squares: targets (rows), judges (columns), residual.
  double grand = 0.0;
  std::vector<double> row_mean(n, 0.0), col_mean(k, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < k; ++j) {
      row_mean[i] += ratings[i][j] / static_cast<double>(k);
      col_mean[j] += ratings[i][j] / static_cast<double>(n);
      grand += ratings[i][j] / static_cast<double>(n * k);
    }
  double ss_rows = 0.0, ss_cols = 0.0, ss_total = 0.0;
  for (std::size_t i = 0; i < n; ++i) ss_rows += (row_mean[i] - grand) * (row_mean[i] - grand);
  ss_rows *= static_cast<double>(k);
  for (std::size_t j = 0; j < k; ++j) ss_cols += (col_mean[j] - grand) * (col_mean[j] - grand);
  ss_cols *= static_cast<double>(n);
  for (const auto& row : ratings)
    for (double x : row) ss_total += (x - grand) * (x - grand);
  const double ss_error = ss_total - ss_rows - ss_cols;
  const double bms = ss_rows / static_cast<double>(n - 1);
  const double jms = ss_cols / static_cast<double>(k - 1);
  const double ems = ss_error / static_cast<double>((n - 1) * (k - 1));
  const double kd = static_cast<double>(k), nd = static_cast<double>(n);
  const double single_den = bms + (kd - 1.0) * ems + kd * (jms - ems) / nd;
  const double average_den = bms + (jms - ems) / nd;
  if (single_den <= 0.0 || average_den <= 0.0) return std::nullopt;
  return TwoWayIcc{(bms - ems) / single_den, (bms - ems) / average_den};
}

std::optional<CompleteRowsIcc> IntraclassCorrelationOfCompleteRows(const RatingTable& ratings) {
  std::vector<std::size_t> judges;
  const std::size_t columns = ratings.empty() ? 0 : ratings.front().size();
  for (std::size_t j = 0; j < columns; ++j)
    for (const auto& row : ratings)
      if (j < row.size() && row[j]) {
        judges.push_back(j);
        break;
      }
  std::vector<std::vector<double>> complete;
  for (const auto& row : ratings) {
    std::vector<double> values;
    for (std::size_t j : judges)
      if (j < row.size() && row[j]) values.push_back(*row[j]);
    if (values.size() == judges.size()) complete.push_back(std::move(values));
  }
  auto icc = IntraclassCorrelation(complete);
  if (!icc) return std::nullopt;
  return CompleteRowsIcc{*icc, complete.size(), judges.size()};
}

}  // namespace odori::session
