// Worker threads kept between the multigrid's parallel loops.
//
// A CG iteration at 6e6 unknowns runs some 600 parallel loops, many on the
// small coarse levels: starting and joining threads for each took 2.3 s of
// system time in a 30 s solve (benchmarks/results/flow.md). The workers
// here sleep between loops and are woken for the next one.
#pragma once
#include <cstdint>
#include <functional>

namespace tetrapore {

/// Calls job(b) for every b in [0, blocks), each exactly once, on `threads`
/// threads (> 1): the caller and threads - 1 pooled workers. Returns false,
/// having run nothing, when the pool is busy (a loop of another thread, or a
/// loop started from inside a job); the caller then runs the loop its own
/// way. The first exception of a job is rethrown here, and the blocks not
/// yet started are skipped.
bool run_on_pool(std::int64_t blocks, int threads,
                 const std::function<void(std::int64_t)>& job);

}  // namespace tetrapore
