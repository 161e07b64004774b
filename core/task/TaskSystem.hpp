// The one task system of the library: oneTBB (Debian libtbb-dev). Parallel loops go through
// these helpers, whose iterations must be independent (each writes only its own outputs), so
// results are the same bit for bit whatever the thread count or the schedule. A loop that
// reduces keeps one partial per chunk of a fixed partition and combines them in index order.
#pragma once

#include <cstddef>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>
#include <utility>

#if defined(__SANITIZE_THREAD__)
// ThreadSanitizer sees no synchronisation inside the uninstrumented libtbb.so, so every read a
// loop body makes of what the caller wrote before the loop (captures, inputs) would be a race.
// The TSan build (tests/sanitize.sh thread) tells it about the loop's fork and join instead:
// the caller releases `fork` before the loop and every chunk acquires it; every chunk releases
// `join` at its end and the caller acquires it after the loop. Chunks get no edge from one
// another, so a race between two iterations is still reported.
extern "C" void __tsan_acquire(void* addr);
extern "C" void __tsan_release(void* addr);
#endif

namespace semshade::task {

namespace detail {
struct ForkJoin {
#if defined(__SANITIZE_THREAD__)
    char fork = 0, join = 0;
    ForkJoin() {
        __tsan_release(&fork);
    }
    ~ForkJoin() {
        __tsan_acquire(&join);
    }
    void enter() {
        __tsan_acquire(&fork);
    }
    void leave() {
        __tsan_release(&join);
    }
#else
    void enter() {}
    void leave() {}
#endif
};
} // namespace detail

/// Calls fn(begin, end) on disjoint chunks that together cover [0, n), in any order and on any
/// thread; chunks hold about `grain` indices or more (cheap iterations want bigger ones).
template <class Index, class F> void forChunks(Index n, Index grain, F&& fn) {
    if (n <= 0) return;
    detail::ForkJoin sync;
    tbb::parallel_for(tbb::blocked_range<Index>(Index(0), n, grain < 1 ? Index(1) : grain),
                      [&fn, &sync](const tbb::blocked_range<Index>& r) {
                          sync.enter();
                          fn(r.begin(), r.end());
                          sync.leave();
                      });
}

/// Calls fn(i) once for each i in [0, n), each index a task of its own: for few items of very
/// different cost (put the expensive ones first).
template <class F> void forEach(size_t n, F&& fn) {
    if (n == 0) return;
    detail::ForkJoin sync;
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, n, 1),
        [&fn, &sync](const tbb::blocked_range<size_t>& r) {
            sync.enter();
            for (size_t i = r.begin(); i != r.end(); ++i)
                fn(i);
            sync.leave();
        },
        tbb::simple_partitioner());
}

/// Runs fn with the task system's parallel loops on at most `threads` threads (0: all of them).
template <class F> void withThreads(int threads, F&& fn) {
    if (threads <= 0) {
        std::forward<F>(fn)();
        return;
    }
    tbb::task_arena arena(threads);
    arena.execute(std::forward<F>(fn));
}

} // namespace semshade::task
