#include "roughlabel/core/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

#include "roughlabel/core/options_check.h"

namespace roughlabel {

int ParallelWorkers(size_t n, int threads, size_t chunk) {
  const size_t chunks = chunk == 0 ? n : (n + chunk - 1) / chunk;
  const size_t workers = std::min<size_t>(ResolveThreads(threads), std::max<size_t>(1, chunks));
  return static_cast<int>(workers);
}

void ParallelFor(size_t n, int threads, size_t chunk,
                 const std::function<void(int worker, size_t begin, size_t end)>& fn) {
  if (n == 0) return;
  chunk = std::max<size_t>(1, chunk);
  const size_t chunks = (n + chunk - 1) / chunk;
  const int workers = ParallelWorkers(n, threads, chunk);
  std::atomic<size_t> next{0};
  // The first exception of any worker stops the hand-out and is rethrown here, after every
  // thread has joined (thrown on a worker thread it would otherwise end the process).
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&](int worker) {
    try {
      for (size_t k = next.fetch_add(1); k < chunks; k = next.fetch_add(1)) {
        fn(worker, k * chunk, std::min(n, (k + 1) * chunk));
      }
    } catch (...) {
      next = chunks;
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  try {
    for (int w = 1; w < workers; ++w) pool.emplace_back(work, w);
  } catch (const std::system_error&) {
    // The system gave fewer threads than asked for: the ones started and this one share it.
  }
  work(0);
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace roughlabel
