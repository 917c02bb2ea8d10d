#include "ablate_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <tuple>

#include "roughlabel/io/files.h"
#include "roughlabel/labeling/ablation_plot.h"

namespace roughlabel::pipeline {
namespace {

// Shortest text that reads back as the same double (%.17g is exact; %.9g is enough for a
// table of means and keeps the CSV readable: the values are computed the same every run).
std::string Number(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.9g", v);
  return buffer;
}

// For people: 1 decimal from 10, 2 from 1, else 3.
std::string Short(double v) {
  char buffer[40];
  const double a = std::fabs(v);
  std::snprintf(buffer, sizeof(buffer), a >= 10 ? "%.1f" : a >= 1 ? "%.2f" : "%.3f", v);
  return buffer;
}

std::string Csv(const AblationSummary& s) {
  std::ostringstream out;
  out << "session,variant,metric,value\n";
  // Session order, then variant order, then metric order (the order the values were made in
  // is variant-major; people read a session's row together).
  std::map<std::string, size_t> session_rank, variant_rank, metric_rank;
  for (size_t i = 0; i < s.sessions.size(); ++i) session_rank[s.sessions[i]] = i;
  for (size_t i = 0; i < s.table.variants.size(); ++i) variant_rank[s.table.variants[i]] = i;
  const auto& metrics = AblationMetrics();
  for (size_t i = 0; i < metrics.size(); ++i) metric_rank[metrics[i].name] = i;
  std::vector<evaluation::AblationValue> values = s.values;
  std::stable_sort(values.begin(), values.end(), [&](const auto& a, const auto& b) {
    return std::make_tuple(session_rank[a.session], variant_rank[a.variant],
                           metric_rank[a.metric]) <
           std::make_tuple(session_rank[b.session], variant_rank[b.variant], metric_rank[b.metric]);
  });
  for (const auto& v : values) {
    out << v.session << "," << v.variant << "," << v.metric << "," << Number(v.value) << "\n";
  }
  return out.str();
}

std::string Markdown(const AblateOptions& o, const AblationSummary& s) {
  std::ostringstream md;
  md << "# Ablation results\n\n";
  md << "Command: `" << o.command_line << "`\n\n";
  md << "Sessions (" << s.sessions.size() << "):";
  for (const auto& name : s.sessions) md << " " << name;
  md << ". Reference: "
     << (o.reference == "truth"
             ? "truth (each variant's labeling from the true rig, trajectory and time offset)"
             : "variant `" + o.reference + "`")
     << ". Mean ± sd over the sessions (n when fewer than all); **bold** = best.\n\n";
  md << "| variant |";
  for (const auto& m : s.table.metrics) md << " " << m.name << " |";
  md << "\n|---|";
  for (size_t i = 0; i < s.table.metrics.size(); ++i) md << "---:|";
  md << "\n";
  for (const std::string& v : s.table.variants) {
    md << "| " << v << " |";
    for (const auto& m : s.table.metrics) {
      const evaluation::AblationCell c = s.table.Cell(v, m.name);
      if (c.n == 0) {
        md << " – |";
        continue;
      }
      std::string cell = Short(c.mean);
      if (c.n > 1) cell += " ± " + Short(c.sd);
      if (c.n < static_cast<int>(s.sessions.size())) cell += " (n=" + std::to_string(c.n) + ")";
      md << " " << (c.best ? "**" + cell + "**" : cell) << " |";
    }
    md << "\n";
  }
  md << "\nMetrics:\n";
  for (const auto& m : s.table.metrics) {
    md << "- `" << m.name << "`: " << m.description
       << (m.better == evaluation::Better::kHigher  ? " (higher is better)"
           : m.better == evaluation::Better::kLower ? " (lower is better)"
                                                    : "")
       << "\n";
  }
  md << "\nVariants:\n";
  for (const auto& v : o.variants) md << "- `" << v.name << "`: " << v.source << "\n";
  if (!s.failures.empty()) {
    md << "\nFailed (no values):\n";
    for (const auto& f : s.failures) md << "- " << f << "\n";
  }
  return md.str();
}

// The library's plots are RGB, as the batch report's: io writes them the same way.
Status WritePng(const std::string& path, const cv::Mat& rgb) {
  return io::WriteImageAtomic(path, rgb);
}

}  // namespace

Status WriteAblationResults(const AblateOptions& o, AblationSummary* s) {
  const std::string dir = o.results_dir.empty() ? o.out_dir : o.results_dir;
  ROUGHLABEL_RETURN_IF_ERROR(io::MakeDirectories(dir));
  s->results_csv = dir + "/results.csv";
  s->results_md = dir + "/results.md";
  s->plots_dir = dir + "/plots";
  ROUGHLABEL_RETURN_IF_ERROR(io::WriteFileAtomic(s->results_csv, Csv(*s)));
  ROUGHLABEL_RETURN_IF_ERROR(io::WriteFileAtomic(s->results_md, Markdown(o, *s)));
  ROUGHLABEL_RETURN_IF_ERROR(io::MakeDirectories(s->plots_dir));
  std::vector<std::string> line;
  for (const auto& v : o.variants) {
    if (v.sweep_member) line.push_back(v.name);
  }
  for (const auto& m : s->table.metrics) {
    ROUGHLABEL_RETURN_IF_ERROR(
        WritePng(s->plots_dir + "/" + m.name + ".png",
                 labeling::RenderAblationBars(s->table, m.name, m.name + ": " + m.description)));
    // The sweep plots show what the swept error does to the labels: not the rig errors.
    if (o.sweep_x.empty() || m.better == evaluation::Better::kLower) continue;
    ROUGHLABEL_RETURN_IF_ERROR(
        WritePng(s->plots_dir + "/sweep_" + m.name + ".png",
                 labeling::RenderAblationSweep(s->table, o.sweep_x, m.name, line,
                                               m.name + " against " + o.sweep_x)));
  }
  return Status::Ok();
}

}  // namespace roughlabel::pipeline
