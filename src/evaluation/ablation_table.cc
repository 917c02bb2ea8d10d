#include "roughlabel/evaluation/ablation_table.h"

#include <cmath>
#include <set>

namespace roughlabel::evaluation {

AblationCell AblationTable::Cell(const std::string& variant, const std::string& metric) const {
  const auto it = cells.find({variant, metric});
  return it == cells.end() ? AblationCell() : it->second;
}

AblationTable SummarizeAblation(const std::vector<AblationValue>& values,
                                const std::vector<std::string>& variants,
                                const std::vector<AblationMetric>& metrics) {
  AblationTable table;
  table.variants = variants;
  const std::set<std::string> known_variants(variants.begin(), variants.end());
  std::map<std::pair<std::string, std::string>, std::vector<double>> samples;
  for (const AblationValue& v : values) {
    if (known_variants.count(v.variant) == 0 || !std::isfinite(v.value)) continue;
    samples[{v.variant, v.metric}].push_back(v.value);
  }
  for (const AblationMetric& metric : metrics) {
    bool any = false;
    for (const std::string& variant : variants) {
      const auto it = samples.find({variant, metric.name});
      if (it == samples.end()) continue;
      any = true;
      const std::vector<double>& x = it->second;
      AblationCell cell;
      cell.n = static_cast<int>(x.size());
      double sum = 0.0;
      for (double xi : x) sum += xi;
      cell.mean = sum / cell.n;
      double ss = 0.0;
      for (double xi : x) ss += (xi - cell.mean) * (xi - cell.mean);
      cell.sd = cell.n > 1 ? std::sqrt(ss / (cell.n - 1)) : 0.0;
      table.cells[{variant, metric.name}] = cell;
    }
    if (!any) continue;
    table.metrics.push_back(metric);
    if (metric.better == Better::kNeither) continue;
    const std::string* best = nullptr;
    double best_mean = 0.0;
    for (const std::string& variant : variants) {
      const auto it = table.cells.find({variant, metric.name});
      if (it == table.cells.end()) continue;
      const double m = it->second.mean;
      const bool better = metric.better == Better::kHigher ? m > best_mean : m < best_mean;
      if (best == nullptr || better) {
        best = &variant;
        best_mean = m;
      }
    }
    // A metric on which every variant scores the same has no best.
    bool all_equal = true;
    for (const std::string& variant : variants) {
      const auto it = table.cells.find({variant, metric.name});
      if (it != table.cells.end()) all_equal = all_equal && it->second.mean == best_mean;
    }
    if (!all_equal) table.cells[{*best, metric.name}].best = true;
  }
  return table;
}

}  // namespace roughlabel::evaluation
