#pragma once
// A CanPort decorator that injects faults into what it receives: the vcan counterpart of the
// LoopbackBus's per-port faults, with the same draws (hal/loopback/fault_model.hpp) plus delay
// and reordering. Each receiving process draws for itself, so every delivery of a frame is
// faulted independently, as on the in-process bus. Sending is untouched (the other receivers
// draw for the frame). Fixed capacity, no allocation after construction.
//
// Delay: a frame is held until now + its drawn delay; frames behind it pass it.
// Reordering: a frame is held until the next frame has been served, at most hold_ns.
// Frames are taken from the inner port one at a time until one is due, so only frames waiting
// on time are held; if kHeld of them wait, the oldest is served early (counted).
#include <cstddef>
#include <cstdint>

#include "hal/can_port.hpp"
#include "hal/clock.hpp"
#include "hal/loopback/fault_model.hpp"

namespace fleet::sim {

class FaultInjectingPort final : public hal::CanPort {
public:
    static constexpr std::size_t kHeld = 64;

    /// hold_ns bounds how long a reordered frame waits for a successor (the last frame of a
    /// tick has none); 0 takes delay_max_ns, or 1 ms when that is 0 too.
    FaultInjectingPort(hal::CanPort& inner, const hal::Clock& clock, const hal::loopback::FaultRates& rates,
                       hal::TimeNs hold_ns = 0);

    hal::CanStatus send(const hal::CanFrame& frame) override { return inner_.send(frame); }
    hal::CanStatus receive(hal::CanFrame& out) override;
    hal::CanStatus receive_until(hal::CanFrame& out, hal::TimeNs deadline_ns) override;
    hal::CanStatus receive_until_from(hal::CanFrame& out, hal::TimeNs now_ns, hal::TimeNs deadline_ns) override;
    hal::CanStatus set_filters(const hal::CanFilter* filters, std::size_t count) override {
        return inner_.set_filters(filters, count);
    }
    hal::CanErrorCounters counters() const override { return inner_.counters(); }

    /// Deliveries drawn and what they suffered.
    const hal::loopback::FaultCounts& fault_counts() const { return model_.counts(); }
    /// Frames served to the caller (duplicates count twice, lost ones not at all).
    std::uint64_t served() const { return served_; }
    /// Served frames with a flipped bit: each must be rejected by the receiver's E2E CRC check.
    std::uint64_t corrupted_served() const { return corrupted_served_; }
    std::size_t held() const { return count_; }
    /// Frames served before their time because every slot was taken.
    std::uint64_t served_early() const { return served_early_; }

private:
    struct Held {
        hal::CanFrame frame;
        hal::TimeNs release_ns = 0;   ///< served at or after this time (0: at once)
        hal::TimeNs give_up_ns = 0;   ///< a reordered frame without successor is served then
        bool waiting = false;         ///< reordered, no successor yet
        bool corrupted = false;       ///< carries a flipped bit
    };

    void take(const hal::CanFrame& f);  ///< draws its faults and holds what is left of it
    void push(const hal::CanFrame& f, bool corrupted, hal::TimeNs release_ns, bool reorder, hal::TimeNs now);
    bool pop_due(hal::CanFrame& out, hal::TimeNs now);
    void remove(std::size_t i);         ///< serves held frame i
    hal::TimeNs next_due() const;       ///< earliest time a held frame becomes due
    bool has_room() const { return count_ + 2 <= kHeld; }  ///< a frame and its duplicate fit

    hal::CanPort& inner_;
    const hal::Clock& clock_;
    hal::loopback::FaultModel model_;
    hal::TimeNs hold_ns_;
    Held held_[kHeld];
    std::size_t count_ = 0;
    std::size_t timed_ = 0;  ///< held frames with a release or give-up time
    std::uint64_t served_ = 0;
    std::uint64_t served_early_ = 0;
    std::uint64_t corrupted_served_ = 0;
};

}  // namespace fleet::sim
