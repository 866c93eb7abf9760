#include "frame_timer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

FrameStats time_frames(int frames, const std::function<void()>& render) {
    render();   // warm-up: caches, page faults, lazily built tables
    std::vector<double> ms;
    for (int i = 0; i < frames; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        render();
        const auto t1 = std::chrono::steady_clock::now();
        ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    }
    FrameStats stats;
    stats.frames = frames;
    if (ms.empty()) return stats;
    std::sort(ms.begin(), ms.end());
    const std::size_t n = ms.size();
    stats.median_ms = n % 2 ? ms[n / 2] : 0.5 * (ms[n / 2 - 1] + ms[n / 2]);
    stats.min_ms = ms.front();
    stats.max_ms = ms.back();
    return stats;
}

std::string json_string(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') { out += '\\'; out += c; }
        else if ((unsigned char)c < 0x20) { char buf[8]; std::snprintf(buf, sizeof buf, "\\u%04x", c); out += buf; }
        else out += c;
    }
    return out + "\"";
}

std::string frames_json(const std::string& chapter, int width, int height, double step_mm,
                        int threads, const FrameStats& stats, std::uint64_t samples,
                        const std::map<std::string, std::string>& extra) {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "{\"chapter\": %s, \"width\": %d, \"height\": %d, \"step_mm\": %.7g, "
                  "\"threads\": %d, \"frames\": %d, \"median_ms\": %.3f, \"min_ms\": %.3f, "
                  "\"max_ms\": %.3f, \"samples\": %llu",
                  json_string(chapter).c_str(), width, height, step_mm, threads, stats.frames,
                  stats.median_ms, stats.min_ms, stats.max_ms, (unsigned long long)samples);
    std::string out = buf;
    for (const auto& [key, value] : extra) out += ", " + json_string(key) + ": " + value;
    return out + "}";
}
