// Rows of the image in parallel on all cores (docs/02_sampling.md, "Using every core").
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
    std::atomic<int> next_row{0};
    auto worker = [&] {
        for (int y = next_row++; y < height; y = next_row++) render_row(y);
    };
    std::vector<std::thread> pool;
    pool.reserve(std::size_t(threads));
    // A thread that cannot start (a memory or process limit) is not an error: the threads
    // already running take its rows, and the image is the same (docs/hardening.md).
    for (int i = 1; i < threads; ++i) {
        try {
            pool.emplace_back(worker);
        } catch (const std::system_error&) {
            break;
        }
    }
    worker();
    for (auto& t : pool) t.join();
}
