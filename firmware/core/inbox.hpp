#pragma once
// Receive side of one frame family: decode, E2E sequence check per sender, and the
// latest accepted value per vehicle index. Stored by index, so what a node computes
// after SYNC does not depend on the order frames arrived in (docs/design.md §6).
// Fixed capacity (the family's instance count); no allocation.
#include <cstdint>

#include "core/codec_status.hpp"
#include "core/e2e.hpp"
#include "hal/can_frame.hpp"

namespace fleet::core {

template <class Msg>
class Inbox {
public:
    static constexpr std::uint8_t kCapacity = Msg::kInstances;

    /// Frames lost in a row are counted (lost_frames) and the next one is taken: it is fresh, and
    /// rejecting it would turn three lost frames into four. Any gap the 4-bit alive counter can
    /// express is taken: freshness comes from the tick (SyncGate, each frame's TickEcho), not from
    /// the counter, which only has to catch a repeated (stuck or replayed) frame.
    static constexpr std::uint8_t kMaxLostInARow = kAliveCounterModulo - 2u;

    explicit Inbox(std::uint8_t max_counter_delta = kMaxLostInARow + 1u) {
        for (auto& rx : sequence_) rx = AliveCounterRx(max_counter_delta);
    }

    /// Instances at or beyond n (vehicles the mission does not have) are rejected as
    /// UnknownSender: a forged frame on an unused ID never becomes data.
    void limit_instances(std::uint8_t n) { limit_ = n < kCapacity ? n : kCapacity; }

    /// True when the frame's ID belongs to this family (cheap pre-dispatch test).
    static bool owns(const hal::CanFrame& f) {
        return !f.extended && f.id >= Msg::kBaseId && f.id < Msg::kBaseId + Msg::kInstances;
    }

    /// Decodes and sequence-checks f; stores it on success. Rejections are counted in
    /// `rejects` with their reason and never change the stored value. O(fields).
    CodecStatus offer(const hal::CanFrame& f, RejectCounters& rejects) {
        std::uint8_t instance = 0;
        return offer(f, rejects, instance);
    }

    /// As offer(); on Ok, `instance` is the sender's index (the frame's ID within the family),
    /// the one to read with latest(instance). Unchanged on a rejection.
    CodecStatus offer(const hal::CanFrame& f, RejectCounters& rejects, std::uint8_t& instance) {
        return offer(f, rejects, instance, [](const Msg&) { return CodecStatus::Ok; });
    }

    /// As offer(), with a content check (`validate(msg)` returns Ok or a reason, e.g. Stale)
    /// that runs before the sequence check: a frame it refuses does not advance the sender's
    /// alive counter, so a forged frame cannot make the real next one look repeated.
    template <class Validate>
    CodecStatus offer(const hal::CanFrame& f, RejectCounters& rejects, std::uint8_t& instance_out,
                      Validate&& validate) {
        Msg m;
        std::uint8_t instance = 0;
        CodecStatus st = decode(f, m, instance);  // generated codec, found by ADL
        if (st == CodecStatus::Ok && instance >= limit_) st = CodecStatus::UnknownSender;
        if (st == CodecStatus::Ok) st = validate(static_cast<const Msg&>(m));
        if (st == CodecStatus::Ok) {
            const SequenceStatus seq = sequence_[instance].check(m.alive_counter);
            if (seq == SequenceStatus::Repeated) st = CodecStatus::Repeated;
            if (seq == SequenceStatus::Skipped) st = CodecStatus::Skipped;
        }
        if (!rejects.accept(st, f.id)) return st;
        latest_[instance] = m;
        received_mask_ |= (1ull << instance);
        ++accepted_[instance];
        instance_out = instance;
        return st;
    }

    bool has(std::uint8_t instance) const { return instance < kCapacity && ((received_mask_ >> instance) & 1u) != 0u; }
    /// Latest accepted value; default-constructed until has(instance).
    const Msg& latest(std::uint8_t instance) const { return latest_[instance < kCapacity ? instance : 0]; }
    std::uint32_t accepted(std::uint8_t instance) const { return accepted_[instance < kCapacity ? instance : 0]; }
    std::uint32_t lost_frames(std::uint8_t instance) const {
        return sequence_[instance < kCapacity ? instance : 0].lost_frames();
    }
    /// lost_frames summed over every sender.
    std::uint32_t total_lost_frames() const {
        std::uint32_t n = 0;
        for (const AliveCounterRx& rx : sequence_) n += rx.lost_frames();
        return n;
    }
    /// Bit i set when vehicle i has delivered at least one frame.
    std::uint64_t received_mask() const { return received_mask_; }

private:
    static_assert(Msg::kInstances >= 1u && Msg::kInstances <= 64u, "received_mask holds 64 instances");
    Msg latest_[kCapacity] = {};
    AliveCounterRx sequence_[kCapacity];
    std::uint32_t accepted_[kCapacity] = {};
    std::uint64_t received_mask_ = 0;
    std::uint8_t limit_ = kCapacity;
};

}  // namespace fleet::core
