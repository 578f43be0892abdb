#pragma once
// A hal::CanPort in front of a recorded bus: receive() serves the next recorded frame that
// passes the acceptance filters (like a controller's filter bank), send() captures what the
// node transmits, stamped with the step it belongs to, in a fixed buffer the driver drains
// to the output file between frames (so file I/O never falls inside a measured step).
#include <cstddef>
#include <cstdint>

#include "hal/can_port.hpp"
#include "replay/replay_file.hpp"

namespace fleet::replay {

struct PortCounters {
    std::uint32_t filtered = 0;       ///< recorded frames the acceptance filters refused
    std::uint32_t write_errors = 0;   ///< captured frames the output file did not take
};

class ReplayCanPort final : public hal::CanPort {
public:
    static constexpr std::size_t kMaxFilters = 16;
    static constexpr std::size_t kTxCapacity = 128;  ///< frames one on_frame() may send

    explicit ReplayCanPort(ReplayReader& input) : input_(input) {}

    hal::CanStatus send(const hal::CanFrame& frame) override;
    hal::CanStatus receive(hal::CanFrame& out) override;
    /// A replayed bus has no time of its own: the next frame or, at the end, Timeout.
    hal::CanStatus receive_until(hal::CanFrame& out, hal::TimeNs deadline_ns) override;
    hal::CanStatus set_filters(const hal::CanFilter* filters, std::size_t count) override;
    hal::CanErrorCounters counters() const override { return counters_; }

    /// Step index stamped on the frames sent from now on.
    void set_step(std::uint32_t step) { step_ = step; }
    /// Writes the captured frames (in send order) as output records and empties the buffer.
    bool flush_to(ReplayWriter& out);

    std::size_t pending() const { return pending_; }
    bool input_ended() const { return input_.ended(); }
    bool input_failed() const { return input_.failed(); }
    const PortCounters& port_counters() const { return port_counters_; }

private:
    bool accepts(const hal::CanFrame& f) const;

    ReplayReader& input_;
    hal::CanFilter filters_[kMaxFilters] = {};
    std::size_t filter_count_ = 0;
    hal::CanFrame tx_[kTxCapacity] = {};
    std::uint32_t tx_step_[kTxCapacity] = {};
    std::size_t pending_ = 0;
    std::uint32_t step_ = 0;
    hal::CanErrorCounters counters_;
    PortCounters port_counters_;
};

}  // namespace fleet::replay
