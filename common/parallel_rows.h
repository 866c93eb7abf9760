// Rows of the image in parallel on all cores (docs/02_sampling.md, "Every core").
// Each row is computed by exactly one thread from the same inputs, so the image is
// bit-identical for any thread count; threads take the next free row from a shared counter,
// which balances rows that cost more (through the volume) against rows that miss it.
#pragma once

#include <algorithm>
#include <atomic>
#include <system_error>
#include <thread>
#include <vector>

inline int default_thread_count() { return int(std::max(1u, std::thread::hardware_concurrency())); }

template <class RowFunction>
void parallel_rows(int height, int threads, RowFunction&& render_row) {
    threads = std::clamp(threads, 1, std::max(1, height));
    // The counter every thread writes, alone on its cache line (64 bytes), away from the data
    // the threads read for every sample.
    struct alignas(64) Counter { std::atomic<int> value{0}; };
    Counter next_row;
    auto worker = [&] {
        for (int y = next_row.value++; y < height; y = next_row.value++) render_row(y);
    };
    if (threads == 1) {
        worker();
        return;
    }
    // With several threads the calling thread only waits.  Its stack holds what every worker
    // reads for every sample (the callers' closures, the sampler); were it a worker too, its own
    // locals, written for every sample, could share a cache line with them, and each write
    // would make the others' next read a miss ("false sharing": measured up to 50% more CPU
    // time per frame in chapter 06 on 2 threads, depending on where the stack happened to start).
    std::vector<std::thread> pool;
    pool.reserve(std::size_t(threads));
    // A thread that cannot start (a memory or process limit) is not an error: the threads
    // already running take its rows, and the image is the same (docs/hardening.md).
    for (int i = 0; i < threads; ++i) {
        try {
            pool.emplace_back(worker);
        } catch (const std::system_error&) {
            break;
        }
    }
    if (pool.empty()) worker();   // none could start: this thread takes every row
    for (auto& t : pool) t.join();
}
