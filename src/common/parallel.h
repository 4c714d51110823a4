// The one worker pool: runs task(i) for every i in [0, count) on a few threads, each index exactly once, handed
// out in increasing order as threads free up. Callers write each result to its own slot (indexed by i), so the
// output never depends on the thread count or on which thread finished first.
#pragma once

#include <cstddef>
#include <functional>

namespace proxycook {

// The worker count for a `--jobs` value: `jobs` itself when > 0, else one per hardware thread (at least 1).
unsigned resolveJobs(int jobs);

// Runs task(0) .. task(count - 1) on min(jobs, count) threads (jobs as from resolveJobs; 1 runs them all on the
// calling thread). Blocks until every task has returned. A task that throws stops the handing out of further
// indices; the first exception is rethrown on the calling thread once the others have finished (so a task that
// must not stop the others catches its own exceptions).
void parallelFor(size_t count, unsigned jobs, const std::function<void(size_t)>& task);

}  // namespace proxycook
