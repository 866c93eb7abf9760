// A data race on purpose, to show that the ThreadSanitizer stage sees one (docs/hardening.md,
// "Threads").  Every row of parallel_rows (common/parallel_rows.h) adds its number to one sum:
//   race_on_purpose racy     the sum is a plain integer: every thread reads and writes it
//                            unsynchronised, a data race (and a wrong sum, now and then)
//   race_on_purpose atomic   the sum is a std::atomic: no race, and ThreadSanitizer is quiet
// Each row first works for a while on its own (about a millisecond), so that all four threads are
// busy at once and their additions to the sum overlap: with rows that take no time the first
// thread may take them all before the others start, and there is no race to see.
// It prints the sum of 0 .. 63.  tests/hardening/tsan_sees_a_race.sh runs both.
#include <atomic>
#include <cstdio>
#include <string>
#include <vector>

#include "parallel_rows.h"

int main(int argc, char** argv) {
    const std::string mode = argc == 2 ? argv[1] : "";
    if (mode != "racy" && mode != "atomic") {
        std::fprintf(stderr, "usage: race_on_purpose racy|atomic\n");
        return 2;
    }
    const int rows = 64, threads = 4;
    std::vector<double> own_work(rows);   // each row writes only its own entry: no race
    auto work_on = [&](int y) {
        double x = y;
        for (int i = 0; i < 200000; ++i) x = x * 0.999999 + 1.0;
        own_work[std::size_t(y)] = x;
    };
    long long sum = 0;
    if (mode == "racy") {
        parallel_rows(rows, threads, [&](int y) { work_on(y); sum += y; });   // the race
    } else {
        std::atomic<long long> shared_sum{0};
        parallel_rows(rows, threads, [&](int y) { work_on(y); shared_sum += y; });
        sum = shared_sum;
    }
    std::printf("%lld\n", sum);
    return 0;
}
