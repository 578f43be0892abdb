#include "hal/loopback/loopback_bus.hpp"

#include "hal/loopback/loopback_port.hpp"

namespace hal::loopback {

LoopbackBus::LoopbackBus(const hal::Clock& clock, const LoopbackBusConfig& config)
    : clock_(clock),
      config_(config),
      ports_(config.max_ports, nullptr),
      port_pending_(config.max_ports, 0),
      pending_(config.pending_capacity),
      faults_(config.faults) {}

LoopbackBus::~LoopbackBus() {
    for (LoopbackPort* port : ports_) {
        if (port != nullptr) port->on_bus_destroyed();
    }
}

TimeNs LoopbackBus::frame_time_ns(const CanFrame& frame) const {
    if (config_.bit_rate_bps == 0) return 0;
    const TimeNs bits = frame_bits(frame.dlc, frame.extended);
    const TimeNs rate = config_.bit_rate_bps;
    return (bits * kNsPerS + rate - 1u) / rate;  // round up: a frame never takes less than its bits
}

// Arbitration compares the bits in wire order: 11-bit base ID, then RTR/SRR
// (dominant for a standard data frame, recessive SRR for extended), IDE, then
// the 18-bit ID extension. So a standard frame beats an extended one with the
// same base ID, and an extended frame with a lower base ID beats both.
std::uint32_t LoopbackBus::arbitration_key(const CanFrame& frame) {
    if (!frame.extended) return (frame.id & kCanStdIdMask) << 19;
    const std::uint32_t base = (frame.id >> 18) & kCanStdIdMask;
    return (base << 19) | (1u << 18) | (frame.id & 0x3FFFFu);
}

bool LoopbackBus::attach(LoopbackPort& port, std::size_t& slot) {
    for (std::size_t i = 0; i < ports_.size(); ++i) {
        if (ports_[i] == nullptr) {
            ports_[i] = &port;
            port_pending_[i] = 0;
            slot = i;
            return true;
        }
    }
    return false;
}

void LoopbackBus::detach(std::size_t slot) {
    // Frames that finished before now were seen by others; the rest never leave.
    process();
    for (std::size_t i = pending_count_; i > 0; --i) {
        if (pending_[i - 1].sender == slot) remove_pending(i - 1);
    }
    port_pending_[slot] = 0;
    ports_[slot] = nullptr;
}

std::size_t LoopbackBus::attached_ports() const {
    std::size_t n = 0;
    for (const LoopbackPort* port : ports_) n += (port != nullptr) ? 1u : 0u;
    return n;
}

CanStatus LoopbackBus::enqueue(std::size_t sender, const CanFrame& frame) {
    const TimeNs now = clock_.now_ns();
    // Settle everything before this instant so finished frames free their pool
    // slots; frames of the current instant stay pending so that a burst sent at
    // one instant still arbitrates as a whole.
    if (now > 0) process_until(now - 1);
    if (pending_count_ >= pending_.size() || port_pending_[sender] >= config_.tx_queue_limit) {
        return CanStatus::TxFull;
    }
    Pending& p = pending_[pending_count_++];
    p.frame = frame;
    p.queued_ns = now;
    p.seq = next_seq_++;
    p.arbitration_key = arbitration_key(frame);
    p.sender = sender;
    ++port_pending_[sender];
    return CanStatus::Ok;
}

void LoopbackBus::process() { process_until(clock_.now_ns()); }

// One frame per iteration: the bus goes idle at bus_free_ns_ (or, if nothing
// was waiting then, at the earliest later queue time); every frame queued by
// that instant contends and the lowest (key, seq) wins. Frames queued while
// a frame is on the wire wait for the next idle instant, so nothing preempts.
// Nothing is committed until a frame's transmission ends, which makes the
// result independent of when receivers happen to poll.
void LoopbackBus::process_until(TimeNs t_ns) {
    while (pending_count_ > 0) {
        TimeNs earliest = pending_[0].queued_ns;
        for (std::size_t i = 1; i < pending_count_; ++i) {
            if (pending_[i].queued_ns < earliest) earliest = pending_[i].queued_ns;
        }
        const TimeNs start = earliest > bus_free_ns_ ? earliest : bus_free_ns_;
        if (start > t_ns) return;

        std::size_t winner = pending_count_;
        for (std::size_t i = 0; i < pending_count_; ++i) {
            const Pending& p = pending_[i];
            if (p.queued_ns > start) continue;
            if (winner == pending_count_ || p.arbitration_key < pending_[winner].arbitration_key ||
                (p.arbitration_key == pending_[winner].arbitration_key && p.seq < pending_[winner].seq)) {
                winner = i;
            }
        }
        const TimeNs duration = frame_time_ns(pending_[winner].frame);
        const TimeNs end = start + duration;
        if (end > t_ns) return;  // still on the wire

        const Pending done = pending_[winner];
        remove_pending(winner);
        if (port_pending_[done.sender] > 0) --port_pending_[done.sender];
        bus_free_ns_ = end;
        stats_.frames_delivered++;
        stats_.busy_ns += duration;
        stats_.last_delivery_ns = end;
        deliver(done, end);
    }
}

void LoopbackBus::deliver(const Pending& p, TimeNs delivered_ns) {
    const bool faulty = faults_.active();
    for (std::size_t i = 0; i < ports_.size(); ++i) {
        LoopbackPort* port = ports_[i];
        if (port == nullptr) continue;
        if (i == p.sender && !port->receive_own_) continue;
        if (!faulty || !port->accepts(p.frame)) {
            port->deliver(p.frame, delivered_ns);
            continue;
        }
        const FaultDecision d = faults_.draw(p.frame);
        FaultCounts& in = port->faults_in_;
        ++in.draws;
        port->gaps_.record(p.frame, !d.lost && d.corrupt_bit < 0);
        if (d.lost) {
            ++stats_.faults_lost;
            ++in.lost;
            continue;
        }
        CanFrame f = p.frame;
        FaultModel::apply(d, f);
        if (d.corrupt_bit >= 0) {
            ++stats_.faults_corrupted;
            in.corrupted += d.duplicate ? 2u : 1u;  // deliveries with a flipped bit
        }
        port->deliver(f, delivered_ns);
        if (d.duplicate) {
            ++stats_.faults_duplicated;
            ++in.duplicated;
            port->deliver(f, delivered_ns);
        }
    }
}

// Order in the pool carries no meaning (selection is by key and seq), so an
// O(1) swap-with-last removal is enough.
void LoopbackBus::remove_pending(std::size_t index) {
    --pending_count_;
    if (index != pending_count_) pending_[index] = pending_[pending_count_];
}

}  // namespace hal::loopback
