#pragma once
// The frame sequence both vcan peers agree on: SYNC ticks, UAV states and UGV
// setpoints with per-ID alive counters, interleaved with frames the receiver's
// kernel filters must drop. Deterministic, so the receiver can check every frame.
#include <cstdint>

#include "core/e2e.hpp"
#include "fleet_can/codecs.hpp"

namespace fleet::vcan_test {

constexpr std::uint32_t kNoiseId = 0x7F0;  ///< outside every filter of the receiver

struct SequenceItem {
    hal::CanFrame frame;
    bool noise = false;
};

class ExchangeSequence {
public:
    /// Item k of the sequence; must be called with k = 0, 1, 2, ... in order.
    SequenceItem next() {
        const std::uint32_t k = k_++;
        SequenceItem item;
        switch (k % 4) {
            case 0: {
                can::SimSync m;
                m.tick = k / 4;
                m.tick_period_ms = 100;
                m.phase = static_cast<std::uint8_t>((k / 4) % 3);
                m.alive_counter = sync_tx_.next();
                can::encode(m, 0, item.frame);
                break;
            }
            case 1: {
                const std::uint8_t uav = static_cast<std::uint8_t>((k / 4) % can::UavState::kInstances);
                can::UavState m;
                m.pos_x_m = static_cast<float>((k * 37u) % 13000u) * 0.01f - 15.0f;
                m.pos_y_m = static_cast<float>((k * 91u) % 13000u) * 0.01f - 15.0f;
                m.tick_echo = static_cast<std::uint8_t>(k / 4);
                m.alive_counter = uav_tx_[uav].next();
                can::encode(m, uav, item.frame);
                break;
            }
            case 2: {
                const std::uint8_t ugv = static_cast<std::uint8_t>((k / 4) % can::UgvSetpoint::kInstances);
                can::UgvSetpoint m;
                m.vel_x_mps = static_cast<float>(static_cast<int>(k % 4001u) - 2000) * 0.001f;
                m.vel_y_mps = static_cast<float>(2000 - static_cast<int>((k * 7u) % 4001u)) * 0.001f;
                m.tick_echo = static_cast<std::uint8_t>(k / 4);
                m.alive_counter = ugv_tx_[ugv].next();
                can::encode(m, ugv, item.frame);
                break;
            }
            default:
                item.noise = true;
                item.frame.id = kNoiseId;
                item.frame.dlc = 2;
                item.frame.data[0] = static_cast<std::uint8_t>(k);
                item.frame.data[1] = static_cast<std::uint8_t>(k >> 8);
                break;
        }
        return item;
    }

private:
    std::uint32_t k_ = 0;
    core::AliveCounterTx sync_tx_;
    core::AliveCounterTx uav_tx_[can::UavState::kInstances];
    core::AliveCounterTx ugv_tx_[can::UgvSetpoint::kInstances];
};

}  // namespace fleet::vcan_test
