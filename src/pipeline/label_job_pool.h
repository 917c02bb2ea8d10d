// A small bounded job pool for the label pipeline: the main thread reads and labels frames,
// workers encode and write their files (the expensive part). Internal.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "roughlabel/core/status.h"

namespace roughlabel::pipeline {

class JobPool {
 public:
  // threads <= 1: jobs run inline in Submit(). Otherwise `threads` workers and a queue of at
  // most 2 * threads jobs (bounded memory: each job holds one frame's images).
  explicit JobPool(int threads) : capacity_(threads > 1 ? 2 * threads : 0) {
    for (int i = 0; threads > 1 && i < threads; ++i) workers_.emplace_back([this] { Work(); });
  }
  ~JobPool() { Finish(); }
  JobPool(const JobPool&) = delete;
  JobPool& operator=(const JobPool&) = delete;

  // Runs or queues `job`; returns the first error any job has returned so far.
  Status Submit(std::function<Status()> job) {
    if (workers_.empty()) {
      Status s = job();
      if (!s.ok() && error_.ok()) error_ = s;
      return error_;
    }
    std::unique_lock<std::mutex> lock(mu_);
    not_full_.wait(lock, [this] { return static_cast<int>(queue_.size()) < capacity_; });
    queue_.push_back(std::move(job));
    not_empty_.notify_one();
    return error_;
  }

  // Waits for every job, stops the workers; the first error, if any.
  Status Finish() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      done_ = true;
      not_empty_.notify_all();
    }
    for (auto& w : workers_) w.join();
    workers_.clear();
    std::lock_guard<std::mutex> lock(mu_);
    return error_;
  }

 private:
  void Work() {
    for (;;) {
      std::function<Status()> job;
      {
        std::unique_lock<std::mutex> lock(mu_);
        not_empty_.wait(lock, [this] { return done_ || !queue_.empty(); });
        if (queue_.empty()) return;
        job = std::move(queue_.front());
        queue_.pop_front();
        not_full_.notify_one();
      }
      Status s = job();
      if (!s.ok()) {
        std::lock_guard<std::mutex> lock(mu_);
        if (error_.ok()) error_ = s;
      }
    }
  }

  const int capacity_;
  std::mutex mu_;
  std::condition_variable not_empty_, not_full_;
  std::deque<std::function<Status()>> queue_;
  std::vector<std::thread> workers_;
  bool done_ = false;
  Status error_;
};

}  // namespace roughlabel::pipeline
