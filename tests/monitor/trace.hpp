#pragma once
// A finite trace as test data (README §1.1), independent of firmware types: per sample, per
// location type, the locations with position and the two attribute fields (uav cx/cy,
// ugv tx/ty, signal sigma, obstacle r). Values are float because that is what the bus and the
// engine carry; the reference evaluator widens them to double.
#include <array>
#include <cstdint>
#include <vector>

namespace fleet::monitor::testing {

constexpr int kTypes = 5;  // uav, ugv, signal, obstacle, target

struct Loc4 {
    float x = 0.0f;
    float y = 0.0f;
    float a0 = 0.0f;
    float a1 = 0.0f;
};

struct TraceSample {
    std::array<std::vector<Loc4>, kTypes> loc;
};

struct Trace {
    double period_s = 1.0;
    std::array<int, kTypes> count{};
    std::vector<TraceSample> samples;
};

}  // namespace fleet::monitor::testing
