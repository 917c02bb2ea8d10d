// The numbers of an ablation (`roughlabel ablate`): one value per session x variant x metric,
// summarised per variant and metric as mean +- sample standard deviation over the sessions,
// and the best variant per metric. Pure: pipeline/ablate writes the files.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace roughlabel::evaluation {

struct AblationValue {
  std::string session;
  std::string variant;
  std::string metric;
  double value = 0.0;  // finite (a metric that could not be computed has no value)
};

enum class Better { kHigher, kLower, kNeither };

struct AblationMetric {
  std::string name;  // e.g. "imu_agreement"
  Better better = Better::kHigher;
  std::string description;  // one line for the tables: what it is, unit
};

struct AblationCell {
  int n = 0;          // sessions with a value
  double mean = 0.0;  // over them
  double sd = 0.0;    // sample standard deviation (n - 1); 0 when n == 1
  // The best mean of its metric (the first of equal ones); none for kNeither or when every
  // variant has the same mean.
  bool best = false;
};

struct AblationTable {
  std::vector<std::string> variants;    // in the order given
  std::vector<AblationMetric> metrics;  // the given ones that have at least one value
  std::map<std::pair<std::string, std::string>, AblationCell> cells;  // (variant, metric)

  // The cell, or one with n == 0.
  AblationCell Cell(const std::string& variant, const std::string& metric) const;
};

// Values of variants or metrics not listed are ignored.
AblationTable SummarizeAblation(const std::vector<AblationValue>& values,
                                const std::vector<std::string>& variants,
                                const std::vector<AblationMetric>& metrics);

}  // namespace roughlabel::evaluation
