#include "roughlabel/pipeline/batch.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>

#include "batch_report.h"
#include "batch_session.h"
#include "roughlabel/core/options_check.h"
#include "roughlabel/core/parallel.h"
#include "roughlabel/core/stopwatch.h"
#include "roughlabel/io/files.h"
#include "roughlabel/io/output_dir.h"

namespace roughlabel::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

std::string Duration(double s) {
  char buf[32];
  if (s < 120) {
    std::snprintf(buf, sizeof(buf), "%.0f s", s);
  } else if (s < 7200) {
    std::snprintf(buf, sizeof(buf), "%.0f min", s / 60);
  } else {
    std::snprintf(buf, sizeof(buf), "%.1f h", s / 3600);
  }
  return buf;
}

// One line per finished session on stderr, with the overall ETA (sessions run in parallel:
// the rate is sessions finished per wall second).
class BatchProgress {
 public:
  BatchProgress(bool enabled, int total) : enabled_(enabled), total_(total), t0_(Clock::now()) {}
  void Step(const std::string& line) {
    std::lock_guard<std::mutex> lock(mu_);
    if (enabled_) std::cerr << "batch: " << line << std::endl;
  }
  void Finished(const BatchSessionResult& r) {
    std::lock_guard<std::mutex> lock(mu_);
    ++done_;
    if (!enabled_) return;
    const double elapsed = SecondsSince(t0_);
    std::ostringstream line;
    line << "batch: [" << done_ << "/" << total_ << "] " << r.name << " " << r.status
         << ": calibration " << StepRunName(r.calibration_step) << ", frames "
         << StepRunName(r.frames_step) << ", labels " << StepRunName(r.label_step);
    if (r.label_step == StepRun::kRan || r.label_step == StepRun::kCached) {
      line << " (" << r.labeled_frames << "/" << r.frames << " frames labeled)";
    }
    if (!r.reason.empty()) line << "; " << r.reason;
    if (done_ < total_) {
      line << "; elapsed " << Duration(elapsed) << ", ETA "
           << Duration(elapsed / done_ * (total_ - done_));
    }
    std::cerr << line.str() << std::endl;
  }

 private:
  std::mutex mu_;
  const bool enabled_;
  const int total_;
  int done_ = 0;
  const Clock::time_point t0_;
};

std::vector<io::SessionEntry> SortedByName(std::vector<io::SessionEntry> sessions) {
  std::stable_sort(sessions.begin(), sessions.end(),
                   [](const auto& a, const auto& b) { return a.name < b.name; });
  return sessions;
}

void Count(BatchSummary* s) {
  s->ok = s->failed = s->skipped = 0;
  for (const auto& r : s->sessions) {
    if (r.status == "ok") ++s->ok;
    if (r.status == "failed") ++s->failed;
    if (r.status == "skipped") ++s->skipped;
  }
}

// Runs this machine's share of the sessions, `jobs` at once.
std::vector<BatchSessionResult> RunSessions(const BatchOptions& o,
                                            const std::vector<io::SessionEntry>& share) {
  std::vector<BatchSessionResult> results(share.size());
  const int jobs = std::max(1, std::min<int>(o.jobs, static_cast<int>(share.size())));
  const int label_threads = std::max(1, ResolveThreads(o.threads) / jobs);
  BatchProgress progress(o.progress, static_cast<int>(share.size()));
  ParallelFor(share.size(), jobs, 1, [&](int, size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      results[i] = RunBatchSession(o, share[i], label_threads,
                                   [&](const std::string& line) { progress.Step(line); });
      progress.Finished(results[i]);
    }
  });
  return results;
}

// Every listed session's recorded result (merge): this run's where it ran one, else its
// session.json; the names without one go to `missing`.
std::vector<BatchSessionResult> CollectResults(const BatchOptions& o,
                                               const std::vector<io::SessionEntry>& all,
                                               std::vector<BatchSessionResult> ran,
                                               std::vector<std::string>* missing) {
  std::vector<BatchSessionResult> out;
  for (const auto& s : all) {
    const auto it = std::find_if(ran.begin(), ran.end(),
                                 [&](const BatchSessionResult& r) { return r.name == s.name; });
    if (it != ran.end()) {
      out.push_back(std::move(*it));
      continue;
    }
    if (!s.skip_reason.empty()) {
      BatchSessionResult skipped;
      skipped.name = s.name;
      skipped.bag_path = s.bag_path;
      skipped.status = "skipped";
      skipped.reason = s.skip_reason;
      out.push_back(std::move(skipped));
      continue;
    }
    // The recorded steps are checked against the current inputs and flags (nothing runs).
    BatchSessionResult r = RunBatchSession(o, s, 1, [](const std::string&) {});
    if (r.stale) {
      missing->push_back(s.name + " (" + r.reason + ")");
      continue;
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace

Status BatchOptions::Check() const {
  if (sessions.empty()) return Status::Error("`sessions` is empty: there is nothing to run");
  if (out_dir.empty()) return Status::Error("`out_dir` is required (the batch's output folder)");
  ROUGHLABEL_CHECK_FIELD(jobs >= 1 && jobs <= kMaxThreads, "jobs", "in [1, 256]", jobs);
  ROUGHLABEL_CHECK_FIELD(threads >= 0, "threads", ">= 0 (0 = every core)", threads);
  ROUGHLABEL_CHECK_FIELD(shard_count >= 1 && shard_count <= 100000, "shard_count", "in [1, 100000]",
                         shard_count);
  ROUGHLABEL_CHECK_FIELD(shard_index >= 0 && shard_index < shard_count, "shard_index",
                         "in [0, shard_count)", shard_index);
  if (merge && shard_count != 1) {
    return Status::Error("`merge` reads every shard's results: give no `shard`");
  }
  std::set<std::string> names;
  for (const auto& s : sessions) {
    if (!names.insert(s.name).second) {
      return Status::Error("session name '" + s.name + "' is listed twice");
    }
  }
  // The templates' paths are the batch's to fill in: checked with stand-ins.
  ROUGHLABEL_RETURN_IF_ERROR(InField("label", label.Check()));
  CalibrateSessionOptions c = calibration;
  c.bag_path = c.rig_path = c.out_path = "(per session)";
  ROUGHLABEL_RETURN_IF_ERROR(InField("calibration", c.Check()));
  ROUGHLABEL_RETURN_IF_ERROR(InField("dataset", dataset.Check()));
  return InField("consistency", consistency.Check());
}

std::vector<io::SessionEntry> ShardSessions(std::vector<io::SessionEntry> sessions, int index,
                                            int count) {
  sessions = SortedByName(std::move(sessions));
  std::vector<io::SessionEntry> out;
  for (size_t i = 0; i < sessions.size(); ++i) {
    if (static_cast<int>(i % static_cast<size_t>(count)) == index) out.push_back(sessions[i]);
  }
  return out;
}

StatusOr<BatchSummary> RunBatch(const BatchOptions& o) {
  const auto t0 = Clock::now();
  ROUGHLABEL_RETURN_IF_ERROR(o.Check());
  ROUGHLABEL_RETURN_IF_ERROR(io::CheckWritableDirectory(o.out_dir, "`out_dir`"));
  ROUGHLABEL_RETURN_IF_ERROR(io::MakeDirectories(o.out_dir));
  if (o.shard_count == 1) {
    // A killed run's temporaries of the report files (only those at the top: the sessions
    // and the dataset clean their own).
    io::OutputLayout top;
    top.File(kBatchReportJson)
        .File(kBatchReportMd)
        .File(kBatchReportPlot)
        .File(kBatchDatasetStepJson);
    (void)io::RemoveStaleTemporaries(o.out_dir, top);  // best effort, as for the sessions
  }
  const std::vector<io::SessionEntry> all = SortedByName(o.sessions);
  BatchSummary summary;
  std::vector<BatchSessionResult> ran;
  if (!o.merge) ran = RunSessions(o, ShardSessions(all, o.shard_index, o.shard_count));
  if (o.shard_count > 1) {
    summary.sessions = std::move(ran);
    Count(&summary);
    summary.seconds = SecondsSince(t0);
    return summary;
  }
  summary.sessions = CollectResults(o, all, std::move(ran), &summary.missing);
  Count(&summary);
  if (!summary.missing.empty()) {
    summary.seconds = SecondsSince(t0);
    return summary;  // no dataset or report from part of the sessions
  }
  ROUGHLABEL_RETURN_IF_ERROR(WriteBatchOutputs(o, &summary));
  summary.seconds = SecondsSince(t0);
  return summary;
}

std::string FormatBatchSummary(const BatchSummary& s) {
  std::ostringstream out;
  size_t width = 7;
  for (const auto& r : s.sessions) width = std::max(width, r.name.size());
  char buf[512];
  std::snprintf(buf, sizeof(buf), "%-*s  %-7s  %-11s  %-7s  %-7s  %7s  %8s  %s\n",
                static_cast<int>(width), "session", "status", "calibration", "frames", "labels",
                "frames", "labeled", "time_s");
  out << buf;
  for (const auto& r : s.sessions) {
    std::snprintf(buf, sizeof(buf), "%-*s  %-7s  %-11s  %-7s  %-7s  %7d  %8d  %.1f\n",
                  static_cast<int>(width), r.name.c_str(), r.status.c_str(),
                  StepRunName(r.calibration_step), StepRunName(r.frames_step),
                  StepRunName(r.label_step), r.frames, r.labeled_frames, r.seconds);
    out << buf;
  }
  out << s.ok << " ok, " << s.failed << " failed, " << s.skipped << " skipped";
  if (!s.missing.empty()) {
    out << "; " << s.missing.size() << " without a result (run their shards first):";
    for (const auto& m : s.missing) out << " " << m;
  }
  out << "\n";
  for (const auto& r : s.sessions) {
    if (r.status != "ok") out << "  " << r.name << " " << r.status << ": " << r.reason << "\n";
  }
  for (const auto& f : s.flagged) out << "  inconsistent: " << f << "\n";
  if (s.built_dataset) {
    out << "dataset " << (s.dataset_cached ? "(unchanged) " : "") << s.dataset.out_dir << ": "
        << s.dataset.frames_used << " frames\n";
  }
  if (!s.report_md_path.empty()) out << "report " << s.report_md_path << "\n";
  out << "in " << s.seconds << " s\n";
  return out.str();
}

}  // namespace roughlabel::pipeline
