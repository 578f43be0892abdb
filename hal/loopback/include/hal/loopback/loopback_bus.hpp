#pragma once
// In-process broadcast CAN bus with CAN arbitration and an optional bit-time
// model. Single-threaded and lazy: nothing happens between calls; the bus is
// brought up to the clock's current time whenever a port receives or
// process() is called, so a run is a pure function of the send/advance script.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "hal/can_frame.hpp"
#include "hal/can_port.hpp"
#include "hal/clock.hpp"
#include "hal/loopback/fault_model.hpp"
#include "hal/time.hpp"

namespace hal::loopback {

class LoopbackPort;

/// Seeded fault injection on delivery, per receiving port (a frame a port's filters take):
/// lost, one bit flipped in the payload (the E2E CRC must catch it), or delivered twice
/// (fault_model.hpp). Delay and reordering are drawn by the receive side's
/// FaultInjectingPort (sim_host/faults); this bus delivers in arbitration order.
using LoopbackFaults = FaultRates;

/// Sizes and timing of a LoopbackBus; fixed for the bus's lifetime.
struct LoopbackBusConfig {
    std::uint32_t bit_rate_bps = 0;        ///< 0 = ideal bus: frames take no time
    std::size_t max_ports = 64;            ///< attach slots
    std::size_t pending_capacity = 1024;   ///< frames awaiting/under transmission, all ports
    std::size_t tx_queue_limit = 1024;     ///< pending frames per port (its "txqueuelen")
    std::size_t rx_fifo_capacity = 512;    ///< RX FIFO depth of every port
    LoopbackFaults faults;
};

class LoopbackBus {
public:
    struct Stats {
        std::uint64_t frames_delivered = 0;  ///< frames that completed transmission
        TimeNs busy_ns = 0;                  ///< sum of frame times; load = busy_ns / elapsed
        TimeNs last_delivery_ns = 0;         ///< end of the last completed frame
        std::uint64_t faults_lost = 0;       ///< deliveries dropped by LoopbackFaults
        std::uint64_t faults_corrupted = 0;  ///< deliveries with a flipped payload bit
        std::uint64_t faults_duplicated = 0; ///< deliveries made twice
    };

    /// Allocates the port table and pending pool once (sizes from config);
    /// nothing allocates afterwards. The clock must outlive the bus.
    explicit LoopbackBus(const hal::Clock& clock, const LoopbackBusConfig& config = LoopbackBusConfig{});
    /// Detaches every port still attached (their calls then fail with IoError).
    ~LoopbackBus();
    LoopbackBus(const LoopbackBus&) = delete;
    LoopbackBus& operator=(const LoopbackBus&) = delete;

    /// Worst-case (fully stuffed) frame length in bit times, incl. the 3-bit
    /// interframe space (Davis et al. 2007): 11-bit ID: 8s + 47 + floor((34 + 8s - 1)/4),
    /// 29-bit ID: 8s + 67 + floor((54 + 8s - 1)/4); s = min(dlc, 8). 135 for s = 8.
    static constexpr std::uint32_t frame_bits(std::uint8_t dlc, bool extended) {
        const std::uint32_t s = dlc > kCanMaxDlc ? kCanMaxDlc : dlc;
        return extended ? 8u * s + 67u + (54u + 8u * s - 1u) / 4u
                        : 8u * s + 47u + (34u + 8u * s - 1u) / 4u;
    }

    /// Time the frame occupies this bus, rounded up to whole ns; 0 on an ideal bus. O(1).
    TimeNs frame_time_ns(const CanFrame& frame) const;
    /// Completes every transmission that ends at or before the clock's now and
    /// delivers those frames to the ports' RX FIFOs. O(frames x (pending + ports)).
    void process();
    /// Bus statistics so far. O(1).
    Stats stats() const { return stats_; }
    /// Frames queued or on the wire (not yet delivered). O(1).
    std::size_t pending() const { return pending_count_; }
    /// Ports currently attached. O(max_ports).
    std::size_t attached_ports() const;
    const LoopbackBusConfig& config() const { return config_; }
    const hal::Clock& clock() const { return clock_; }

private:
    friend class LoopbackPort;

    struct Pending {
        CanFrame frame;
        TimeNs queued_ns = 0;
        std::uint64_t seq = 0;             ///< global send order; breaks ID ties
        std::uint32_t arbitration_key = 0; ///< lower wins (see arbitration_key())
        std::size_t sender = 0;            ///< slot of the sending port
    };

    static std::uint32_t arbitration_key(const CanFrame& frame);
    /// Port-facing: claim a slot. False when all slots are taken.
    bool attach(LoopbackPort& port, std::size_t& slot);
    /// Port-facing: settle up to now, drop the port's unsent frames, free the slot.
    void detach(std::size_t slot);
    /// Port-facing: queue a validated frame. Ok or TxFull.
    CanStatus enqueue(std::size_t sender, const CanFrame& frame);
    /// Completes every transmission ending at or before t_ns.
    void process_until(TimeNs t_ns);
    void deliver(const Pending& p, TimeNs delivered_ns);
    void remove_pending(std::size_t index);

    const hal::Clock& clock_;
    LoopbackBusConfig config_;
    std::vector<LoopbackPort*> ports_;       ///< max_ports slots, nullptr = free
    std::vector<std::size_t> port_pending_;  ///< pending frames per slot
    std::vector<Pending> pending_;           ///< pending_capacity entries, [0, pending_count_) used
    std::size_t pending_count_ = 0;
    TimeNs bus_free_ns_ = 0;                 ///< end of the last transmission
    std::uint64_t next_seq_ = 0;
    FaultModel faults_;                      ///< loss, corruption, duplication per delivery
    Stats stats_;
};

}  // namespace hal::loopback
