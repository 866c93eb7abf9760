// "Ring energy" (pitfalls.md 1, wood grain): per-pixel errors averaged over each one-pixel
// annulus about the image centre, then the RMS over the annuli, weighted by their pixels.  Rings
// (an error that depends only on the distance from the centre) survive the annulus average;
// noise averages out.  Used by the stability suite (WoodGrainWithoutJitter) and the GPU tests.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

class RingEnergy {
public:
    explicit RingEnergy(int side) : side_(side), sum_(std::size_t(side), 0.0), pixels_(std::size_t(side), 0) {}

    void add(int x, int y, double error) {   // pixel (x, y) of a side x side image
        const int annulus = int(std::hypot(x + 0.5 - 0.5 * side_, y + 0.5 - 0.5 * side_));
        sum_[std::size_t(annulus)] += error;
        ++pixels_[std::size_t(annulus)];
    }

    double value() const {   // +infinity when no pixel was added
        double weighted = 0.0;
        int pixels = 0;
        for (std::size_t a = 0; a < sum_.size(); ++a) {
            if (pixels_[a] == 0) continue;
            const double mean = sum_[a] / pixels_[a];
            weighted += pixels_[a] * mean * mean;
            pixels += pixels_[a];
        }
        return pixels ? std::sqrt(weighted / pixels) : INFINITY;
    }

private:
    int side_;
    std::vector<double> sum_;
    std::vector<int> pixels_;
};
