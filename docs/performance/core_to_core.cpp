// How long a cache line written by one core takes to reach the other, on
// this machine: (1) one-way latency of a line bounced between the two
// threads (ping-pong on an atomic), (2) a random walk over a buffer of
// 64-byte lines that the reading core wrote itself, against one that the
// other core wrote just before (as a partner row written by the other
// thread's integration and read by this thread's tile).
// Build and run: docs/performance/core_to_core.sh (pins threads to CPUs 0, 1);
// with -DPING_PONG_ONLY it prints one short ping-pong latency (vcpu_modes.sh).
#include <pthread.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <numeric>
#include <random>
#include <thread>
#include <vector>

namespace {

void pin(int cpu) {
    cpu_set_t s;
    CPU_ZERO(&s);
    CPU_SET(cpu, &s);
    pthread_setaffinity_np(pthread_self(), sizeof s, &s);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

alignas(128) std::atomic<long> flag{0};

double ping_pong_ns(long rounds) {
    flag = 0;
    std::thread other([&] {
        pin(1);
        for (long i = 0; i < rounds; ++i) {
            while (flag.load(std::memory_order_acquire) != 2 * i + 1) {}
            flag.store(2 * i + 2, std::memory_order_release);
        }
    });
    pin(0);
    const auto t0 = std::chrono::steady_clock::now();
    for (long i = 0; i < rounds; ++i) {
        flag.store(2 * i + 1, std::memory_order_release);
        while (flag.load(std::memory_order_acquire) != 2 * i + 2) {}
    }
    const double s = seconds_since(t0);
    other.join();
    return s / double(rounds) / 2 * 1e9;
}

struct alignas(64) line {
    std::uint64_t next;
    std::uint64_t pad[7];
};

// each line points at the next of a random cycle; written by `writer_cpu`
void write_cycle(std::vector<line>& buf, const std::vector<std::uint64_t>& order, int writer_cpu) {
    std::thread w([&] {
        pin(writer_cpu);
        for (std::size_t k = 0; k < order.size(); ++k) buf[order[k]].next = order[(k + 1) % order.size()];
    });
    w.join();
}

double walk_ns(const std::vector<line>& buf) {
    pin(0);
    std::uint64_t p = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < buf.size(); ++k) p = buf[p].next;
    const double s = seconds_since(t0);
    if (p == ~0ull) std::puts("");  // keeps the walk
    return s / double(buf.size()) * 1e9;
}

}  // namespace

int main() {
#ifdef PING_PONG_ONLY  // one short measurement, in ns (vcpu_modes.sh)
    std::printf("%.0f", ping_pong_ns(300000));
    return 0;
#endif
    for (int r = 0; r < 3; ++r) std::printf("ping-pong one-way latency: %.1f ns\n", ping_pong_ns(1000000));
    std::mt19937_64 rng(7);
    for (std::size_t kib : {256, 2048, 8192, 32768, 262144}) {
        std::vector<line> buf(kib * 1024 / sizeof(line));
        std::vector<std::uint64_t> order(buf.size());
        std::iota(order.begin(), order.end(), 0);
        std::shuffle(order.begin(), order.end(), rng);
        double own = 1e9, other = 1e9;
        for (int r = 0; r < 5; ++r) {
            write_cycle(buf, order, 0);
            own = std::min(own, walk_ns(buf));
            write_cycle(buf, order, 1);
            other = std::min(other, walk_ns(buf));
        }
        std::printf("random walk over %5zu KiB: written by this core %.1f ns per line, by the other core %.1f ns\n",
                    kib, own, other);
    }
}
