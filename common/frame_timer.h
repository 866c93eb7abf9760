// --frames N: render the same frame N times after one warm-up, and print one JSON line.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>

struct FrameStats {
    int frames = 0;
    double median_ms = 0.0;
    double min_ms = 0.0;
    double max_ms = 0.0;
};

// Calls render() once to warm up, then `frames` times, timing each call.
FrameStats time_frames(int frames, const std::function<void()>& render);

// One JSON object on one line: fixed fields first, then `extra` (already JSON-encoded values).
std::string frames_json(const std::string& chapter, int width, int height, double step_mm,
                        int threads, const FrameStats& stats, std::uint64_t samples,
                        const std::map<std::string, std::string>& extra = {});

std::string json_string(const std::string& s);
