#include "faults/fault_injecting_port.hpp"

namespace fleet::sim {

using hal::CanFrame;
using hal::CanStatus;
using hal::TimeNs;

FaultInjectingPort::FaultInjectingPort(hal::CanPort& inner, const hal::Clock& clock,
                                       const hal::loopback::FaultRates& rates, TimeNs hold_ns)
    : inner_(inner), clock_(clock), model_(rates),
      hold_ns_(hold_ns > 0 ? hold_ns : rates.delay_max_ns > 0 ? rates.delay_max_ns : hal::kNsPerMs) {}

void FaultInjectingPort::push(const CanFrame& f, bool corrupted, TimeNs release_ns, bool reorder, TimeNs now) {
    Held& h = held_[count_++];
    h.frame = f;
    h.corrupted = corrupted;
    h.release_ns = release_ns;
    h.waiting = reorder;
    h.give_up_ns = reorder ? now + hold_ns_ : 0;
    if (release_ns > 0 || reorder) ++timed_;
    // The last frame still waiting for a successor goes behind this one (a run of reordered
    // frames: each is passed by the next).
    for (std::size_t w = count_ - 1; w-- > 0;) {
        if (!held_[w].waiting) continue;
        const Held mine = held_[count_ - 1];
        for (std::size_t k = count_ - 1; k > w; --k) held_[k] = held_[k - 1];
        held_[w] = mine;
        held_[w + 1].waiting = false;
        break;
    }
}

void FaultInjectingPort::take(const CanFrame& in) {
    const hal::loopback::FaultDecision d = model_.draw(in);
    if (d.lost) return;
    CanFrame f = in;
    hal::loopback::FaultModel::apply(d, f);
    // The clock is read only for a frame that waits on time: under User-Mode Linux a read is a syscall.
    const TimeNs now = d.delay_ns > 0 || d.reorder ? clock_.now_ns() : 0;
    const TimeNs release = d.delay_ns > 0 ? now + d.delay_ns : 0;
    // The copy first: the two are the same frame, and a reordered one then waits behind the
    // next delivery, not behind its own copy.
    const bool corrupted = d.corrupt_bit >= 0;
    if (d.duplicate) push(f, corrupted, release, false, now);
    push(f, corrupted, release, d.reorder, now);
}

bool FaultInjectingPort::pop_due(CanFrame& out, TimeNs now) {
    for (std::size_t i = 0; i < count_; ++i) {
        Held& h = held_[i];
        if (h.release_ns > now) continue;
        if (h.waiting && h.give_up_ns > now) continue;
        out = h.frame;
        remove(i);
        return true;
    }
    return false;
}

void FaultInjectingPort::remove(std::size_t i) {
    if (held_[i].release_ns > 0 || held_[i].give_up_ns > 0) --timed_;
    if (held_[i].corrupted) ++corrupted_served_;
    for (std::size_t k = i + 1; k < count_; ++k) held_[k - 1] = held_[k];
    --count_;
    ++served_;
}

TimeNs FaultInjectingPort::next_due() const {
    TimeNs t = 0;
    bool any = false;
    for (std::size_t i = 0; i < count_; ++i) {
        const Held& h = held_[i];
        TimeNs due = h.release_ns;
        if (h.waiting && h.give_up_ns > due) due = h.give_up_ns;
        if (!any || due < t) t = due;
        any = true;
    }
    return t;
}

CanStatus FaultInjectingPort::receive(CanFrame& out) {
    if (!model_.active()) return inner_.receive(out);
    // One frame at a time from the inner port, until one is due: only frames that wait on time
    // (delayed, or reordered and waiting for their successor) stay held.
    for (;;) {
        if (count_ > 0 && pop_due(out, timed_ > 0 ? clock_.now_ns() : 0)) return CanStatus::Ok;
        if (!has_room()) {
            // Every slot holds a frame that waits on time: the oldest is served early rather than
            // the inner port left unread (counted).
            out = held_[0].frame;
            remove(0);
            ++served_early_;
            return CanStatus::Ok;
        }
        CanFrame f;
        if (inner_.receive(f) != CanStatus::Ok) return CanStatus::Empty;
        take(f);
    }
}

CanStatus FaultInjectingPort::receive_until_from(CanFrame& out, TimeNs now_ns, TimeNs deadline_ns) {
    // Without faults the inner port waits directly, from the caller's reading.
    if (!model_.active()) return inner_.receive_until_from(out, now_ns, deadline_ns);
    return receive_until(out, deadline_ns);
}

CanStatus FaultInjectingPort::receive_until(CanFrame& out, TimeNs deadline_ns) {
    if (!model_.active()) return inner_.receive_until(out, deadline_ns);
    for (;;) {
        if (receive(out) == CanStatus::Ok) return CanStatus::Ok;
        const TimeNs now = clock_.now_ns();
        if (now >= deadline_ns) return CanStatus::Timeout;
        TimeNs wait = deadline_ns;
        if (count_ > 0) {
            const TimeNs due = next_due();
            if (due < wait) wait = due > now ? due : now;
        }
        CanFrame f;
        const CanStatus st = inner_.receive_until(f, wait);
        if (st == CanStatus::Ok) {
            take(f);
        } else if (st != CanStatus::Timeout) {
            return st;
        }
    }
}

}  // namespace fleet::sim
