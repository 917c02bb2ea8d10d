// The one parallel loop of the library: items [0, n) handed out in chunks to a few worker
// threads, the calling thread being worker 0. Items must not depend on each other, so the
// result cannot depend on the split or the thread count (same input, same bytes).
#pragma once

#include <cstddef>
#include <functional>

namespace roughlabel {

// How many workers ParallelFor(n, threads, chunk, ...) runs: min(threads, chunks), at least 1.
// threads <= 0 means every core (ResolveThreads).
int ParallelWorkers(size_t n, int threads, size_t chunk);

// Calls fn(worker, begin, end) for consecutive chunks [begin, end) of at most `chunk` items
// covering [0, n), on ParallelWorkers() threads (worker in [0, workers)); chunks are taken in
// order from a shared counter, so faster workers take more. With one worker everything runs
// inline, in order. fn must not throw.
void ParallelFor(size_t n, int threads, size_t chunk,
                 const std::function<void(int worker, size_t begin, size_t end)>& fn);

}  // namespace roughlabel
