#pragma once
// Loops over contiguous chunks whose threads keep their own share of the
// data and steal only when they run out.
//
// Each thread starts with a contiguous share of the chunks (as a static
// schedule: its particles stay in its own cache from pass to pass). A thread
// that finishes early takes chunks from the far end of another thread's
// share, so a thread slowed down by the machine (a busy or shared virtual
// CPU, interrupts on CPU 0) no longer holds the others at the barrier. The
// work done for a chunk does not depend on which thread does it, so results
// stay independent of the thread count and of the stealing.
//
// Measured on the 2-core machine (docs/performance/README.md): one vCPU was
// up to 1.6x slower than the other for seconds at a time, and with a static
// split the faster thread waited a third of the pair pass.
#include <tellin/core/types.hpp>

#include <omp.h>

#include <atomic>
#include <cstdint>
#include <memory>

namespace tellin::parallel {

/// Chunk dispenser for one loop, shared by the threads of one region.
/// Reset (outside the region or in a single) before each loop.
class chunk_queue {
public:
    chunk_queue() = default;
    // the state lives for one loop only: copies start empty
    chunk_queue(const chunk_queue&) {}
    chunk_queue& operator=(const chunk_queue&) { return *this; }

    /// `chunks` chunks split into `shares` contiguous shares.
    void reset(std::size_t chunks, int shares) {
        if (shares < 1) shares = 1;
        if (std::size_t(shares) > capacity_) {
            ranges_ = std::make_unique<range[]>(std::size_t(shares));
            capacity_ = std::size_t(shares);
        }
        shares_ = shares;
        for (int s = 0; s < shares; ++s) {
            const std::uint64_t b = chunks * std::size_t(s) / std::size_t(shares);
            const std::uint64_t e = chunks * std::size_t(s + 1) / std::size_t(shares);
            ranges_[std::size_t(s)].front_back.store(pack(b, e), std::memory_order_relaxed);
        }
        std::atomic_thread_fence(std::memory_order_release);
    }

    /// The next chunk for thread `tid`: the front of its own share, else the
    /// back of the next share that has any left; -1 when all are taken.
    [[nodiscard]] std::int64_t next(int tid) {
        const int own = tid % shares_;
        if (const auto c = take(own, false); c >= 0) return c;
        for (int d = 1; d < shares_; ++d)
            if (const auto c = take((own + d) % shares_, true); c >= 0) return c;
        return -1;
    }

private:
    // front in the low 32 bits, back (exclusive) in the high 32 bits
    static std::uint64_t pack(std::uint64_t f, std::uint64_t b) { return f | (b << 32); }
    struct alignas(64) range {
        std::atomic<std::uint64_t> front_back{0};
    };
    // One chunk off the front (own work) or the back (stealing) of share s.
    std::int64_t take(int s, bool from_back) {
        auto& a = ranges_[std::size_t(s)].front_back;
        std::uint64_t v = a.load(std::memory_order_acquire);
        for (;;) {
            const std::uint64_t f = v & 0xffffffffu, b = v >> 32;
            if (f >= b) return -1;
            const std::uint64_t next = from_back ? pack(f, b - 1) : pack(f + 1, b);
            if (a.compare_exchange_weak(v, next, std::memory_order_acq_rel)) return std::int64_t(from_back ? b - 1 : f);
        }
    }
    std::unique_ptr<range[]> ranges_;
    std::size_t capacity_ = 0;
    int shares_ = 1;
};

/// Inside a parallel region: run body(begin, end) over [0, n) in chunks of
/// `chunk` items, each thread first through its own contiguous share.
/// `q` must have been reset for ceil(n / chunk) chunks.
template <class Body>
void for_chunks_in_region(chunk_queue& q, std::size_t n, std::size_t chunk, Body&& body) {
    const int tid = omp_get_thread_num();
    for (std::int64_t c; (c = q.next(tid)) >= 0;) {
        const std::size_t b = std::size_t(c) * chunk;
        body(b, std::min(n, b + chunk));
    }
}

/// The same as its own parallel region (or serially when the loop is too
/// small to be worth threads).
template <class Body>
void for_chunks(chunk_queue& q, std::size_t n, std::size_t chunk, bool threaded, Body&& body) {
    const std::size_t chunks = (n + chunk - 1) / chunk;
    const int threads = threaded ? omp_get_max_threads() : 1;
    if (threads <= 1 || chunks <= 1) {
        if (n > 0) body(std::size_t(0), n);
        return;
    }
    q.reset(chunks, threads);
    #pragma omp parallel num_threads(threads)
    for_chunks_in_region(q, n, chunk, body);
}

}  // namespace tellin::parallel
