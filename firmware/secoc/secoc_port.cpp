#include "secoc/secoc_port.hpp"

#include "fleet_can/codecs.hpp"

namespace fleet::secoc {

namespace {

constexpr std::uint8_t kAliveCounterByte = 1u;  // E2E header: byte 1 bits 0..3 (can_dbc/README.md)

std::uint16_t counter_bit(const hal::CanFrame& f) {
    const unsigned alive = f.dlc > kAliveCounterByte ? (f.data[kAliveCounterByte] & 0x0Fu) : 0u;
    return static_cast<std::uint16_t>(1u << alive);
}

}  // namespace

SecOcPort::SecOcPort(hal::CanPort& inner, const core::SecOcKey& key, const SecOcOptions& options)
    : inner_(inner), key_(key), options_(options) {
    if (options_.accept_past_ticks > 127u) options_.accept_past_ticks = 127u;
}

int SecOcPort::protected_index(std::uint32_t id) {
    int base = 0;
    for (const can::SecOcPair& p : can::kSecOcPairs) {
        if (id >= p.protected_base && id < p.protected_base + p.count) {
            return base + static_cast<int>(id - p.protected_base);
        }
        base += p.count;
    }
    return -1;
}

int SecOcPort::protected_of_auth(std::uint32_t auth_id) {
    for (const can::SecOcPair& p : can::kSecOcPairs) {
        if (auth_id >= p.auth_base && auth_id < p.auth_base + p.count) {
            return static_cast<int>(p.protected_base + (auth_id - p.auth_base));
        }
    }
    return -1;
}

hal::CanFrame SecOcPort::authenticator(const core::SecOcKey& key, const hal::CanFrame& frame,
                                       std::uint32_t freshness) {
    hal::CanFrame a;
    for (const can::SecOcPair& p : can::kSecOcPairs) {
        if (frame.id >= p.protected_base && frame.id < p.protected_base + p.count) {
            a.id = p.auth_base + (frame.id - p.protected_base);
        }
    }
    a.dlc = core::kSecOcAuthFrameBytes;
    core::SecOcAuthenticator auth;
    auth.freshness_low8 = static_cast<std::uint8_t>(freshness & 0xFFu);
    auth.mac = core::secoc_mac(key, frame.id, frame.data, frame.dlc, freshness, core::kSecOcAuthMacBits);
    std::uint8_t bytes[core::kSecOcAuthFrameBytes];
    core::secoc_pack_authenticator(auth, bytes);
    for (std::uint8_t k = 0; k < core::kSecOcAuthFrameBytes; ++k) a.data[k] = bytes[k];
    return a;
}

bool SecOcPort::sync_tick(const hal::CanFrame& frame, std::uint32_t& tick) {
    can::SimSync s;
    std::uint8_t instance = 0;
    if (can::decode(frame, s, instance) != core::CodecStatus::Ok) return false;
    tick = s.tick;
    return true;
}

hal::CanStatus SecOcPort::send(const hal::CanFrame& frame) {
    if (frame.extended || protected_index(frame.id) < 0) return inner_.send(frame);
    // The time master's SYNC is its own freshness and moves the tick every frame after it uses.
    std::uint32_t freshness = tick_;
    if (frame.id == can::SimSync::kBaseId) {
        if (!sync_tick(frame, freshness)) return hal::CanStatus::Invalid;
        tick_ = freshness;
        expire_pending();
    }
    const hal::CanStatus st = inner_.send(frame);
    if (st != hal::CanStatus::Ok) return st;
    // What this port sent counts as accepted here: a copy of it coming back is a duplicate
    // (or stale), also for the time master that never receives a SYNC of its own.
    IdState& state = ids_[protected_index(frame.id)];
    if (!state.seen || freshness != state.freshness) state.counters = 0;
    state.seen = true;
    state.freshness = freshness;
    state.counters = static_cast<std::uint16_t>(state.counters | counter_bit(frame));
    const hal::CanStatus auth_st = inner_.send(authenticator(key_, frame, freshness));
    if (auth_st != hal::CanStatus::Ok) {
        ++counters_.tx_auth_failed;  // receivers drop the frame as unauthenticated
        return auth_st;
    }
    ++counters_.tx_protected;
    return hal::CanStatus::Ok;
}

hal::CanStatus SecOcPort::receive(hal::CanFrame& out) {
    hal::CanFrame in;
    for (;;) {
        const hal::CanStatus st = inner_.receive(in);
        if (st != hal::CanStatus::Ok) return st;
        if (on_frame(in, out) == Handled::HandUp) return hal::CanStatus::Ok;
    }
}

hal::CanStatus SecOcPort::receive_until(hal::CanFrame& out, hal::TimeNs deadline_ns) {
    return wait_for_frame(out, nullptr, deadline_ns);
}

hal::CanStatus SecOcPort::receive_until_from(hal::CanFrame& out, hal::TimeNs now_ns, hal::TimeNs deadline_ns) {
    return wait_for_frame(out, &now_ns, deadline_ns);
}

hal::CanStatus SecOcPort::wait_for_frame(hal::CanFrame& out, const hal::TimeNs* caller_now_ns, hal::TimeNs deadline_ns) {
    // The caller's reading serves the first wait; a frame this layer keeps (an authenticator,
    // a rejected one) means time has passed: later waits read the clock below.
    hal::CanFrame in;
    for (;;) {
        const hal::CanStatus st = caller_now_ns != nullptr ? inner_.receive_until_from(in, *caller_now_ns, deadline_ns)
                                                           : inner_.receive_until(in, deadline_ns);
        caller_now_ns = nullptr;
        if (st != hal::CanStatus::Ok) return st;
        if (on_frame(in, out) == Handled::HandUp) return hal::CanStatus::Ok;
    }
}

hal::CanStatus SecOcPort::set_filters(const hal::CanFilter* filters, std::size_t count) {
    if (count == 0) return inner_.set_filters(filters, 0);
    if (count > kMaxFilters) return hal::CanStatus::TooMany;
    hal::CanFilter all[2 * kMaxFilters];
    std::size_t n = 0;
    for (std::size_t k = 0; k < count; ++k) {
        all[n++] = filters[k];
        if (filters[k].extended || filters[k].mask == 0) continue;
        const std::uint32_t id = filters[k].id & filters[k].mask;
        for (const can::SecOcPair& p : can::kSecOcPairs) {
            // The filter names (part of) a protected family: admit the matching authenticators.
            if ((p.protected_base & filters[k].mask) == id ||
                (id >= p.protected_base && id < p.protected_base + p.count)) {
                hal::CanFilter f = filters[k];
                f.id = p.auth_base + (filters[k].id - p.protected_base);
                all[n++] = f;
                break;
            }
        }
    }
    return inner_.set_filters(all, n);
}

SecOcPort::Handled SecOcPort::on_frame(const hal::CanFrame& in, hal::CanFrame& out) {
    if (in.extended) {
        out = in;
        ++counters_.rx_passed;
        return Handled::HandUp;
    }
    if (protected_index(in.id) >= 0) {
        hold(in);
        return Handled::Held;
    }
    const int protected_id = protected_of_auth(in.id);
    if (protected_id >= 0) {
        return on_authenticator(in, protected_id, out) ? Handled::HandUp : Handled::Held;
    }
    out = in;
    ++counters_.rx_passed;
    return Handled::HandUp;
}

void SecOcPort::hold(const hal::CanFrame& frame) {
    // Several frames of one ID may wait at once: a burst (the monitor's verdict lines) whose
    // authenticators arbitrate behind it, or a forgery queued in front of the real frame. Each
    // authenticator picks the one it verifies, so a forgery cannot displace the real frame.
    Pending* slot = nullptr;
    for (Pending& p : pending_) {
        if (!p.used) {
            slot = &p;
            break;
        }
        if (slot == nullptr || p.order < slot->order) slot = &p;
    }
    if (slot->used) ++counters_.rejected_unauthenticated;  // table full: the oldest goes
    slot->frame = frame;
    slot->held_at_tick = tick_;
    slot->order = arrivals_++;
    slot->used = true;
}

void SecOcPort::expire_pending() {
    for (Pending& p : pending_) {
        if (p.used && tick_ - p.held_at_tick > options_.accept_past_ticks) {
            p.used = false;
            ++counters_.rejected_unauthenticated;
        }
    }
}

bool SecOcPort::on_authenticator(const hal::CanFrame& auth_frame, int protected_id, hal::CanFrame& out) {
    if (auth_frame.dlc != core::kSecOcAuthFrameBytes) {
        ++counters_.rejected_malformed;
        return false;
    }
    std::uint8_t bytes[core::kSecOcAuthFrameBytes];
    for (std::uint8_t k = 0; k < core::kSecOcAuthFrameBytes; ++k) bytes[k] = auth_frame.data[k];
    const core::SecOcAuthenticator auth = core::secoc_unpack_authenticator(bytes);
    const auto id = static_cast<std::uint32_t>(protected_id);
    const bool is_sync = id == can::SimSync::kBaseId;

    // The candidates of this ID in arrival order; the first whose MAC verifies is the one
    // (at most kPendingCapacity MACs; one when nobody forges).
    Pending* match = nullptr;
    std::uint32_t freshness = 0;
    bool any = false;
    std::uint32_t after = 0;  // arrival order of the last candidate tried, + 1
    for (;;) {
        Pending* next = nullptr;
        for (Pending& p : pending_) {
            if (p.used && p.frame.id == id && p.order >= after && (next == nullptr || p.order < next->order)) {
                next = &p;
            }
        }
        if (next == nullptr) break;
        any = true;
        after = next->order + 1u;
        const hal::CanFrame& f = next->frame;
        std::uint32_t fresh = 0;
        if (is_sync) {
            if (!sync_tick(f, fresh) || static_cast<std::uint8_t>(fresh & 0xFFu) != auth.freshness_low8) continue;
        } else {
            fresh = core::secoc_freshness_from_low8(tick_, auth.freshness_low8);
        }
        if (core::secoc_verify(key_, f.id, f.data, f.dlc, fresh, core::kSecOcAuthMacBits, auth.mac)) {
            match = next;
            freshness = fresh;
            break;
        }
    }
    if (match == nullptr) {
        ++(any ? counters_.rejected_bad_mac : counters_.rejected_orphan_auth);
        return false;
    }
    const hal::CanFrame frame = match->frame;
    match->used = false;  // authentic content; now whether it is fresh

    IdState& state = ids_[protected_index(frame.id)];
    if (is_sync) {
        // Strictly advancing: an old SYNC, or the same one again, is a replay.
        if (state.seen && freshness <= state.freshness) {
            ++(freshness == state.freshness ? counters_.rejected_duplicate : counters_.rejected_stale);
            return false;
        }
    } else {
        const bool in_window = freshness <= tick_ && tick_ - freshness <= options_.accept_past_ticks;
        if (!in_window || (state.seen && freshness < state.freshness)) {
            ++counters_.rejected_stale;
            return false;
        }
        if (state.seen && freshness == state.freshness && (state.counters & counter_bit(frame)) != 0u) {
            ++counters_.rejected_duplicate;
            return false;
        }
    }
    if (!state.seen || freshness != state.freshness) state.counters = 0;
    state.seen = true;
    state.freshness = freshness;
    state.counters = static_cast<std::uint16_t>(state.counters | counter_bit(frame));
    if (is_sync) {
        tick_ = freshness;
        expire_pending();
    }
    ++counters_.rx_authentic;
    out = frame;
    return true;
}

}  // namespace fleet::secoc
