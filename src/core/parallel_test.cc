#include "roughlabel/core/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace roughlabel {
namespace {

TEST(Parallel, WorkersAreCappedByChunksAndAtLeastOne) {
  EXPECT_EQ(ParallelWorkers(10, 4, 5), 2);  // two chunks
  EXPECT_EQ(ParallelWorkers(10, 4, 1), 4);
  EXPECT_EQ(ParallelWorkers(0, 4, 1), 1);
  EXPECT_EQ(ParallelWorkers(10, 1, 1), 1);
  EXPECT_GE(ParallelWorkers(1000, 0, 1), 1);  // 0 = every core
}

TEST(Parallel, EveryItemOnceWhateverTheSplit) {
  for (int threads : {1, 2, 3, 8}) {
    for (size_t chunk : {1u, 3u, 7u, 100u}) {
      std::vector<std::atomic<int>> hits(101);
      std::vector<int> items_per_worker(ParallelWorkers(101, threads, chunk), 0);
      ParallelFor(101, threads, chunk, [&](int worker, size_t begin, size_t end) {
        ASSERT_LT(begin, end);
        ASSERT_LE(end - begin, chunk);
        for (size_t i = begin; i < end; ++i) ++hits[i];
        items_per_worker[worker] += static_cast<int>(end - begin);  // one writer per worker
      });
      int total = 0;
      for (int n : items_per_worker) total += n;
      EXPECT_EQ(total, 101) << threads << " threads, chunk " << chunk;
      for (size_t i = 0; i < hits.size(); ++i) EXPECT_EQ(hits[i].load(), 1) << i;
    }
  }
}

TEST(Parallel, OneWorkerRunsInOrderInline) {
  std::vector<size_t> begins;
  ParallelFor(10, 1, 3, [&](int worker, size_t begin, size_t) {
    EXPECT_EQ(worker, 0);
    begins.push_back(begin);
  });
  EXPECT_EQ(begins, (std::vector<size_t>{0, 3, 6, 9}));
}

TEST(Parallel, AnExceptionOnAWorkerReachesTheCaller) {
  // Thrown on a worker thread (or on the caller's while workers run), it used to end the
  // process through std::terminate; now every thread joins and the caller gets it.
  for (int threads : {1, 4}) {
    for (size_t throw_at : {size_t{0}, size_t{50}, size_t{99}}) {
      std::atomic<int> done{0};
      EXPECT_THROW(ParallelFor(100, threads, 1,
                               [&](int, size_t begin, size_t) {
                                 if (begin == throw_at) throw std::runtime_error("bad item");
                                 ++done;
                               }),
                   std::runtime_error)
          << threads << " threads, throw at " << throw_at;
      EXPECT_LT(done.load(), 100);
    }
  }
}

}  // namespace
}  // namespace roughlabel
