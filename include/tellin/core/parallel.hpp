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

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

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
        reserve(shares);
        shares_ = shares;
        for (int s = 0; s < shares; ++s) {
            const std::uint64_t b = chunks * std::size_t(s) / std::size_t(shares);
            const std::uint64_t e = chunks * std::size_t(s + 1) / std::size_t(shares);
            ranges_[std::size_t(s)].front_back.store(pack(b, e), std::memory_order_relaxed);
        }
        std::atomic_thread_fence(std::memory_order_release);
    }

    /// `chunks` chunks in the `shares` contiguous shares [starts[s],
    /// starts[s + 1]) when starts fits (shares + 1 bounds from 0 to chunks),
    /// else in equal shares.
    void reset(std::size_t chunks, int shares, const std::vector<std::size_t>& starts) {
        if (shares < 1 || starts.size() != std::size_t(shares) + 1 || starts.front() != 0 || starts.back() != chunks)
            return reset(chunks, shares);
        reserve(shares);
        shares_ = shares;
        for (int s = 0; s < shares; ++s)
            ranges_[std::size_t(s)].front_back.store(pack(starts[std::size_t(s)], starts[std::size_t(s) + 1]),
                                                     std::memory_order_relaxed);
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
    void reserve(int shares) {
        if (std::size_t(shares) > capacity_) {
            ranges_ = std::make_unique<range[]>(std::size_t(shares));
            capacity_ = std::size_t(shares);
        }
    }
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
/// small to be worth threads). The threads begin with the shares `starts`
/// (see chunk_queue::reset) when they fit this loop and its thread count,
/// else with equal shares.
template <class Body>
void for_chunks(chunk_queue& q, std::size_t n, std::size_t chunk, bool threaded, const std::vector<std::size_t>& starts,
                Body&& body) {
    const std::size_t chunks = (n + chunk - 1) / chunk;
    const int threads = threaded ? omp_get_max_threads() : 1;
    if (threads <= 1 || chunks <= 1) {
        if (n > 0) body(std::size_t(0), n);
        return;
    }
    q.reset(chunks, threads, starts);
#pragma omp parallel num_threads(threads)
    for_chunks_in_region(q, n, chunk, body);
}

/// Equal shares.
template <class Body>
void for_chunks(chunk_queue& q, std::size_t n, std::size_t chunk, bool threaded, Body&& body) {
    for_chunks(q, n, chunk, threaded, std::vector<std::size_t>{}, std::forward<Body>(body));
}

/// Cuts chunks [0, cost.size()) into `shares` contiguous shares of about
/// equal total cost, into `starts` (shares + 1 bounds). The cuts only move
/// when that lowers the largest share's cost by more than a quarter of an
/// average chunk: each move hands a chunk's data to another core, whose
/// caches must then fetch them, so noise in the costs must not move them.
/// `cut` is a workspace (kept by the caller: no allocation once it has grown).
inline void balance_shares(const std::vector<double>& cost, int shares, std::vector<std::size_t>& starts,
                           std::vector<std::size_t>& cut) {
    const std::size_t chunks = cost.size();
    if (shares < 1) shares = 1;
    auto largest = [&](const std::vector<std::size_t>& st) {
        double m = 0;
        for (std::size_t s = 0; s + 1 < st.size(); ++s) {
            double c = 0;
            for (std::size_t k = st[s]; k < st[s + 1]; ++k) c += cost[k];
            m = std::max(m, c);
        }
        return m;
    };
    double total = 0;
    for (double c : cost) total += c;
    cut.assign(std::size_t(shares) + 1, chunks);
    cut[0] = 0;
    double sum = 0;
    std::size_t k = 0;
    for (int s = 1; s < shares; ++s) {
        const double target = total * s / shares;
        // the chunk boundary whose cumulative cost is nearest the target
        while (k < chunks && sum + cost[k] <= target) sum += cost[k++];
        if (k < chunks && (sum + cost[k] - target) < (target - sum)) sum += cost[k++];
        cut[std::size_t(s)] = std::max(k, cut[std::size_t(s) - 1]);
    }
    const bool valid = starts.size() == cut.size() && starts.front() == 0 && starts.back() == chunks;
    const double average = chunks > 0 ? total / double(chunks) : 0;
    if (!valid || largest(starts) - largest(cut) > 0.25 * average) starts.swap(cut);
}

}  // namespace tellin::parallel
