#pragma once
// Freshness of the time master's SYNC (docs/design.md §6): a SYNC must advance the tick, by at most
// kMaxTickJump (a node that missed more has been declared lost by the time master anyway), and
// the end of the mission (phase 2) is accepted only at or after the mission's last tick. So a
// replayed SYNC of a recorded run (an old tick, or a far-ahead one) and a forged early "ended"
// are rejected as Stale and counted; the node's steps and its end follow only accepted SYNCs.
// Once ended, only a repetition of the end (phase 2, a newer tick) is accepted.
// The first SYNC a node hears sets the tick (a restarted node rejoins at the current tick).
#include <cstdint>

#include "core/codec_status.hpp"
#include "fleet_can/codecs.hpp"
#include "hal/can_frame.hpp"

namespace fleet::nodes {

/// The time master sends the SYNC that ends the mission at end_tick and repeats it this many
/// times, one tick later each (docs/design.md §6): the monitor may spread finishing its
/// engine over them and must have sent its verdicts by the last one. The paper's full spec
/// closes over the end and three repeats; two are left for a lost end or verdict.
constexpr std::uint32_t kEndSyncRepeats = 5;

class SyncGate {
public:
    static constexpr std::uint32_t kMaxTickJump = 50;

    /// end_tick: the first tick at which phase 2 (ended) is plausible; 0 = any.
    explicit SyncGate(std::uint32_t end_tick = 0) : end_tick_(end_tick) {}

    /// Ok when s would be fresh (nothing changes); Stale otherwise. For Inbox::offer's check,
    /// so a stale SYNC leaves the alive-counter state alone.
    core::CodecStatus check(const can::SimSync& s) const {
        const bool advances = !seen_ || (s.tick > last_tick_ && s.tick - last_tick_ <= kMaxTickJump);
        const bool end_ok = s.phase != can::code(can::Phase::Ended) || s.tick >= end_tick_;
        // After the end only a repeated end (a newer tick, phase 2) passes: the time master
        // repeats it for nodes that lost it; nothing can restart the mission.
        const bool after_end_ok = !ended_ || s.phase == can::code(can::Phase::Ended);
        return advances && end_ok && after_end_ok ? core::CodecStatus::Ok : core::CodecStatus::Stale;
    }
    /// Takes a SYNC that passed check() as the current tick.
    void take(const can::SimSync& s) {
        seen_ = true;
        last_tick_ = s.tick;
        ended_ = s.phase == can::code(can::Phase::Ended);
    }
    /// check() + take(); a stale s is counted against `id` in rejects.
    bool accept(const can::SimSync& s, core::RejectCounters& rejects, std::uint32_t id) {
        if (!rejects.accept(check(s), id)) return false;
        take(s);
        return true;
    }
    /// The inbox path every node uses: decode, E2E, freshness, then the tick is taken.
    template <class SyncInbox>
    bool offer(SyncInbox& inbox, const hal::CanFrame& f, core::RejectCounters& rejects) {
        std::uint8_t instance = 0;
        if (inbox.offer(f, rejects, instance, [this](const can::SimSync& s) { return check(s); }) !=
            core::CodecStatus::Ok) {
            return false;
        }
        take(inbox.latest(instance));
        return true;
    }
    bool ended() const { return ended_; }
    std::uint32_t last_tick() const { return last_tick_; }

private:
    std::uint32_t end_tick_;
    std::uint32_t last_tick_ = 0;
    bool seen_ = false;
    bool ended_ = false;
};

/// The mission's extent as a node needs it to tell real senders and times from forged ones.
struct MissionBounds {
    std::uint8_t uavs = 32;      ///< UAV instances that exist (others: UnknownSender)
    std::uint8_t ugvs = 32;
    std::uint32_t end_tick = 0;  ///< the SYNC tick that ends the mission (t_f + one tick); 0 = any
};

}  // namespace fleet::nodes
