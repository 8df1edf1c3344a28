#pragma once
// Stable counting sort of the items 0..n-1 by an integer key, on all threads.
//
// The neighbour search sorts by key three times per rebuild: particles by
// cell, list entries by second particle (the transpose) and saved contact
// histories by particle id. Done serially these were a tenth of a rebuild
// at 128k particles and kept the other thread waiting. Each thread counts
// its own contiguous share of the items; a thread's items of key c then go
// after those of key c from the threads before it, so the result is the
// serial one (items of a key in increasing order) whatever the thread count.
#include <tellin/core/types.hpp>

#include <omp.h>

#include <algorithm>
#include <vector>

namespace tellin {

/// Workspace of counting_sort, kept between calls so that rebuilds do not
/// allocate once they have reached their size.
struct counting_sort_workspace {
    std::vector<index_t> counts;  // one row of key counts per thread
};

/// start[c] .. start[c + 1] are the items with key(i) == c, in increasing i,
/// written to items[start[c]..]; keys must lie in [0, n_keys).
template <class Key>
void counting_sort(std::size_t n, std::size_t n_keys, Key&& key, std::vector<index_t>& start,
                   std::vector<index_t>& items, counting_sort_workspace& ws, const parallel_policy& parallel = {}) {
    start.assign(n_keys + 1, 0);
    items.resize(n);
    const int max_threads = parallel.worth(n) ? omp_get_max_threads() : 1;
    if (max_threads <= 1) {
        for (std::size_t i = 0; i < n; ++i) ++start[std::size_t(key(i)) + 1];
        for (std::size_t c = 0; c < n_keys; ++c) start[c + 1] += start[c];
        ws.counts.assign(start.begin(), start.end() - 1);
        for (std::size_t i = 0; i < n; ++i) items[std::size_t(ws.counts[std::size_t(key(i))]++)] = index_t(i);
        return;
    }
    ws.counts.assign(std::size_t(max_threads) * n_keys, 0);
#pragma omp parallel num_threads(max_threads)
    {
        const auto threads = std::size_t(omp_get_num_threads());
        const auto t = std::size_t(omp_get_thread_num());
        const std::size_t b = n * t / threads, e = n * (t + 1) / threads;
        index_t* mine = ws.counts.data() + t * n_keys;
        for (std::size_t i = b; i < e; ++i) ++mine[std::size_t(key(i))];
#pragma omp barrier
// per key: each thread's first position relative to the key's start
#pragma omp for schedule(static)
        for (std::size_t c = 0; c < n_keys; ++c) {
            index_t sum = 0;
            for (std::size_t u = 0; u < threads; ++u) {
                const index_t v = ws.counts[u * n_keys + c];
                ws.counts[u * n_keys + c] = sum;
                sum += v;
            }
            start[c + 1] = sum;
        }
#pragma omp single
        for (std::size_t c = 0; c < n_keys; ++c) start[c + 1] += start[c];
        for (std::size_t i = b; i < e; ++i) {
            const auto c = std::size_t(key(i));
            items[std::size_t(start[c]) + std::size_t(mine[c]++)] = index_t(i);
        }
    }
}

}  // namespace tellin
