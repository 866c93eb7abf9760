// Rows of the image in parallel on all cores (docs/02_sampling.md, "Using every core").
// Each row is computed by exactly one thread from the same inputs, so the image is
// bit-identical for any thread count; threads take the next free row from a shared counter,
// which balances rows that cost more (through the volume) against rows that miss it.
#pragma once

#include <algorithm>
#include <atomic>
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
    for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();
}
