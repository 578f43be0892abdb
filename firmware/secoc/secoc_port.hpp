#pragma once
// SecOC as a CanPort decorator (AUTOSAR places SecOC between the PDU router and the bus
// interface: here between a node and its port). Layout, MAC and threat model:
// core/secoc.hpp and firmware/secoc/README.md. The protected IDs and their authenticator IDs
// are the DBC's (fleet_can/secoc_plan.hpp, generated).
//
// send():    an unprotected frame goes through; a protected one is sent, then its
//            authenticator (MAC over ID | payload | freshness = the current tick).
// receive(): unprotected frames go through; a protected frame is held in a fixed pending table
//            until an authenticator of its ID verifies it (several may wait: a burst, or a
//            forgery queued in front of the real frame) and is handed up only if also:
//              - freshness: the current tick or up to accept_past_ticks before it (a frame
//                of the previous tick that crossed a SYNC on the bus); a SYNC's freshness is
//                its own tick, which must exceed the last SYNC accepted;
//              - one frame per (ID, freshness, E2E alive counter): a copy is a duplicate.
//            Everything else is dropped and counted by reason (SecOcCounters).
// The current tick is the last SYNC this port sent (the time master) or accepted; 0 before.
//
// Cost: send of a protected frame = one MAC (8 SipRounds, core/siphash.hpp) and one extra
// frame; receive = one MAC per authenticator per frame of its ID waiting before the one it
// verifies (1 without forgeries), O(kPendingCapacity + kSecOcPairCount) lookups.
// Memory: the pending table and 8 bytes per protected ID, all inside the object; no heap.
#include <cstddef>
#include <cstdint>

#include "core/secoc.hpp"
#include "fleet_can/secoc_plan.hpp"
#include "hal/can_port.hpp"

namespace fleet::secoc {

/// Monotonic counters; never reset while the port lives.
struct SecOcCounters {
    std::uint32_t tx_protected = 0;       ///< protected frames sent with their authenticator
    std::uint32_t tx_auth_failed = 0;     ///< authenticator not sent (inner port refused it)
    std::uint32_t rx_authentic = 0;       ///< protected frames verified and handed up
    std::uint32_t rx_passed = 0;          ///< unprotected frames handed up
    /// Protected frame no authenticator verified: dropped after accept_past_ticks + 1 SYNCs,
    /// or pushed out of a full pending table (forged, altered, or its authenticator lost).
    std::uint32_t rejected_unauthenticated = 0;
    std::uint32_t rejected_orphan_auth = 0;  ///< authenticator while no frame of its ID waits
    /// Authenticator that verifies none of the waiting frames of its ID (forged, wrong key, or
    /// recorded >= 128 ticks ago); the frames keep waiting for the right one.
    std::uint32_t rejected_bad_mac = 0;
    std::uint32_t rejected_stale = 0;     ///< freshness outside the window, or SYNC not advancing
    std::uint32_t rejected_duplicate = 0; ///< (ID, freshness, alive counter) already accepted
    std::uint32_t rejected_malformed = 0; ///< authenticator of the wrong length, SYNC undecodable

    std::uint32_t rejected() const {
        return rejected_unauthenticated + rejected_orphan_auth + rejected_bad_mac + rejected_stale +
               rejected_duplicate + rejected_malformed;
    }
};

struct SecOcOptions {
    /// Ticks a protected frame may lag the receiver's tick (lockstep needs 0; 1 lets a frame
    /// that crossed the next SYNC on the bus through). At most 127 (low-8 reconstruction).
    std::uint8_t accept_past_ticks = 1;
};

class SecOcPort final : public hal::CanPort {
public:
    /// Pending protected frames awaiting their authenticator; the oldest is dropped (and
    /// counted unauthenticated) when a new one finds the table full. A port that hears every
    /// frame (the monitor) holds one burst of protected frames before their authenticators win
    /// arbitration: at t_c, 64 setpoints and 32 handoffs of a 32 + 32 fleet (the ID stride).
    static constexpr std::size_t kPendingCapacity = 96;
    /// Filters set_filters() accepts (it adds one per filter for the authenticators).
    static constexpr std::size_t kMaxFilters = 16;

    /// inner and key must outlive the port; the key is copied.
    SecOcPort(hal::CanPort& inner, const core::SecOcKey& key, const SecOcOptions& options = {});

    hal::CanStatus send(const hal::CanFrame& frame) override;
    hal::CanStatus receive(hal::CanFrame& out) override;
    hal::CanStatus receive_until(hal::CanFrame& out, hal::TimeNs deadline_ns) override;
    hal::CanStatus receive_until_from(hal::CanFrame& out, hal::TimeNs now_ns, hal::TimeNs deadline_ns) override;
    /// The given filters plus, for each one naming a protected ID, the same filter moved to its
    /// authenticator's ID (families and their authenticators are 0x20-aligned alike).
    hal::CanStatus set_filters(const hal::CanFilter* filters, std::size_t count) override;
    hal::CanErrorCounters counters() const override { return inner_.counters(); }

    const SecOcCounters& secoc_counters() const { return counters_; }
    std::uint32_t tick() const { return tick_; }

    /// Index of a protected ID in the plan (0..kSecOcProtectedIds-1), or -1.
    static int protected_index(std::uint32_t id);
    /// The protected ID an authenticator ID belongs to, or -1.
    static int protected_of_auth(std::uint32_t auth_id);
    /// The authenticator frame of `frame` at `freshness` (no checks: frame must be protected).
    static hal::CanFrame authenticator(const core::SecOcKey& key, const hal::CanFrame& frame, std::uint32_t freshness);

private:
    /// receive_until(); caller_now_ns, when given, is the time for the first wait.
    hal::CanStatus wait_for_frame(hal::CanFrame& out, const hal::TimeNs* caller_now_ns, hal::TimeNs deadline_ns);
    enum class Handled : std::uint8_t { HandUp, Held };
    Handled on_frame(const hal::CanFrame& in, hal::CanFrame& out);
    bool on_authenticator(const hal::CanFrame& auth, int protected_id, hal::CanFrame& out);
    void hold(const hal::CanFrame& frame);
    void expire_pending();
    /// The tick of a SYNC frame; false if it does not decode.
    static bool sync_tick(const hal::CanFrame& frame, std::uint32_t& tick);

    struct Pending {
        hal::CanFrame frame;
        std::uint32_t held_at_tick = 0;
        std::uint32_t order = 0;  ///< arrival order, for eviction
        bool used = false;
    };
    struct IdState {
        std::uint32_t freshness = 0;   ///< last accepted
        std::uint16_t counters = 0;    ///< alive counters accepted at that freshness (bit k)
        bool seen = false;
    };

    hal::CanPort& inner_;
    core::SecOcKey key_;
    SecOcOptions options_;
    std::uint32_t tick_ = 0;
    std::uint32_t arrivals_ = 0;
    Pending pending_[kPendingCapacity];
    IdState ids_[can::kSecOcProtectedIds];
    SecOcCounters counters_;
};

}  // namespace fleet::secoc
