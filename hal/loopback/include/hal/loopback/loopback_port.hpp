#pragma once
// One node's connection to a LoopbackBus: a hal::CanPort with a fixed RX FIFO
// and hardware-style acceptance filters applied at delivery.
//
// receive_until() never advances time: a single-threaded simulation cannot
// block, so it returns the next frame already delivered by the clock's now,
// else Timeout. Lockstep drivers advance the SimClock and then receive.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "hal/can_frame.hpp"
#include "hal/can_port.hpp"
#include "hal/time.hpp"
#include "hal/loopback/fault_model.hpp"
#include "hal/loopback/sequence_gaps.hpp"

namespace hal::loopback {

class LoopbackBus;

class LoopbackPort final : public hal::CanPort {
public:
    static constexpr std::size_t kMaxFilters = 16;

    /// Allocates the RX FIFO once (bus config rx_fifo_capacity) and attaches.
    /// If the bus has no free slot the port stays detached (attached() false)
    /// and every call fails with IoError. The bus must outlive the port or
    /// be destroyed first (which detaches it).
    explicit LoopbackPort(LoopbackBus& bus);
    /// Settles the bus up to now, drops this port's unsent frames, detaches.
    ~LoopbackPort();
    LoopbackPort(const LoopbackPort&) = delete;
    LoopbackPort& operator=(const LoopbackPort&) = delete;

    /// Queues the frame stamped with the clock's now. Invalid (tx_invalid) for
    /// malformed frames; TxFull (tx_dropped_full) when the bus pool or this
    /// port's queue limit is full. Never blocks. O(pending).
    CanStatus send(const CanFrame& frame) override;
    /// Brings the bus up to now, then pops the FIFO; Empty if nothing was delivered.
    CanStatus receive(CanFrame& out) override;
    /// Same as receive() but reports Timeout instead of Empty; never advances
    /// time and ignores deadline_ns beyond that (see the file comment).
    CanStatus receive_until(CanFrame& out, TimeNs deadline_ns) override;
    /// Copies up to kMaxFilters filters (TooMany otherwise; Invalid for a null
    /// array or an id/mask wider than 29 bits). count 0 accepts every frame.
    /// A filter whose id or mask uses bits above 0x7FF matches extended frames
    /// only, otherwise standard frames only; mask 0 matches both (the same rule
    /// as the SocketCAN port). Applies to frames delivered from now on. O(count).
    CanStatus set_filters(const CanFilter* filters, std::size_t count) override;
    CanErrorCounters counters() const override { return counters_; }

    /// Also deliver this port's own frames to it (default off, like CAN_RAW_RECV_OWN_MSGS).
    void set_receive_own(bool enabled) { receive_own_ = enabled; }
    bool attached() const { return bus_ != nullptr; }
    /// Bus time at which the frame last returned by receive*() finished
    /// transmission (0 before any). Lets tests and logs check bus timing.
    TimeNs last_rx_delivery_ns() const { return last_rx_delivery_ns_; }
    /// Frames waiting in the RX FIFO, as of the last bus processing. O(1).
    std::size_t rx_queued() const { return rx_count_; }
    /// Faults the bus injected into this port's deliveries (LoopbackBusConfig::faults): what a
    /// node behind it must account for (each corrupted delivery one bad-CRC reject).
    const FaultCounts& faults_received() const { return faults_in_; }
    /// The same faults as the gaps they leave per ID (sequence_gaps.hpp): `revealed` is what the
    /// node's alive counters must have counted. Tracked only while the bus injects faults.
    SequenceGapCounts sequence_gaps() const { return gaps_.counts(); }

private:
    friend class LoopbackBus;

    struct RxEntry {
        CanFrame frame;
        TimeNs delivered_ns = 0;
    };

    /// Bus-facing: filter, then push to the FIFO or count an overrun.
    void deliver(const CanFrame& frame, TimeNs delivered_ns);
    /// Bus-facing: the bus is going away.
    void on_bus_destroyed() { bus_ = nullptr; }
    bool accepts(const CanFrame& frame) const;
    CanStatus pop(CanFrame& out);

    LoopbackBus* bus_ = nullptr;
    std::size_t slot_ = 0;
    std::vector<RxEntry> rx_;  ///< ring buffer, sized once
    std::size_t rx_head_ = 0;
    std::size_t rx_count_ = 0;
    CanFilter filters_[kMaxFilters] = {};
    std::size_t filter_count_ = 0;
    bool receive_own_ = false;
    TimeNs last_rx_delivery_ns_ = 0;
    CanErrorCounters counters_;
    FaultCounts faults_in_;
    SequenceGaps gaps_;
};

}  // namespace hal::loopback
