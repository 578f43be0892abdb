#pragma once
// Obstacles a node knows: centre at the tick it was observed, radius, velocity.
// Fixed capacity, identified by scenario index, kept in index order; position_at() extrapolates moving
// obstacles with constant velocity (what the handoff gives the UGVs at t_c).
#include <cstdint>

#include "core/sorted_insert.hpp"

namespace fleet::nodes {

struct Obstacle {
    std::uint8_t index = 0;
    float x_m = 0.0f;  ///< centre at observed_tick
    float y_m = 0.0f;
    float radius_m = 0.0f;
    float vel_x_mps = 0.0f;
    float vel_y_mps = 0.0f;
    std::uint32_t observed_tick = 0;
};

class ObstacleBook {
public:
    static constexpr std::uint8_t kCapacity = 16;

    enum class Update : std::uint8_t { Added, Updated, Full };

    /// Inserts or refreshes the obstacle's centre and radius (velocity kept). O(count).
    Update observe(std::uint8_t index, float x_m, float y_m, float radius_m, std::uint32_t tick) {
        Obstacle* o = find(index);
        if (o == nullptr) {
            if (count_ == kCapacity) {
                ++full_rejects_;
                return Update::Full;
            }
            // Sorted by index: consumers iterate in the same order whatever the arrival order.
            o = &items_[core::open_sorted_slot(items_, count_, index, [](const Obstacle& e) { return e.index; })];
            ++count_;
            *o = Obstacle{};
            o->index = index;
            o->x_m = x_m;
            o->y_m = y_m;
            o->radius_m = radius_m;
            o->observed_tick = tick;
            return Update::Added;
        }
        o->x_m = x_m;
        o->y_m = y_m;
        o->radius_m = radius_m;
        o->observed_tick = tick;
        return Update::Updated;
    }

    /// Sets the velocity of a known obstacle; false if unknown. O(count).
    bool set_velocity(std::uint8_t index, float vx_mps, float vy_mps) {
        Obstacle* o = find(index);
        if (o == nullptr) return false;
        o->vel_x_mps = vx_mps;
        o->vel_y_mps = vy_mps;
        return true;
    }

    std::uint8_t count() const { return count_; }
    const Obstacle& operator[](std::uint8_t i) const { return items_[i < kCapacity ? i : 0]; }
    const Obstacle* get(std::uint8_t index) const {
        for (std::uint8_t i = 0; i < count_; ++i) {
            if (items_[i].index == index) return &items_[i];
        }
        return nullptr;
    }
    std::uint32_t full_rejects() const { return full_rejects_; }

    /// Centre extrapolated to `tick` at tick_period_s per tick.
    static void position_at(const Obstacle& o, std::uint32_t tick, float tick_period_s, float& x_m, float& y_m) {
        const float dt = (static_cast<float>(tick) - static_cast<float>(o.observed_tick)) * tick_period_s;
        x_m = o.x_m + o.vel_x_mps * dt;
        y_m = o.y_m + o.vel_y_mps * dt;
    }

private:
    Obstacle* find(std::uint8_t index) {
        for (std::uint8_t i = 0; i < count_; ++i) {
            if (items_[i].index == index) return &items_[i];
        }
        return nullptr;
    }

    Obstacle items_[kCapacity] = {};
    std::uint8_t count_ = 0;
    std::uint32_t full_rejects_ = 0;
};

}  // namespace fleet::nodes
