#pragma once
// CAN port seam (libcanard style): the application owns the loop, the port only
// moves frames. No call blocks a control step except receive_until(), which
// blocks at most until the given absolute deadline.
#include <cstddef>
#include <cstdint>

#include "hal/can_frame.hpp"
#include "hal/time.hpp"

namespace hal {

enum class CanStatus : std::uint8_t {
    Ok = 0,
    Empty,       ///< receive: nothing pending
    Timeout,     ///< receive_until: deadline passed with nothing received
    TxFull,      ///< send: transmit queue full (ENOBUFS/EAGAIN); frame dropped, counted
    Invalid,     ///< frame malformed (DLC > 8, identifier too wide); rejected, counted
    TooMany,     ///< set_filters: more filters than the port supports
    IoError,     ///< any other driver/OS error; counted
};

/// Monotonic error counters; never reset while the port lives.
struct CanErrorCounters {
    std::uint32_t tx_frames = 0;
    std::uint32_t rx_frames = 0;
    std::uint32_t tx_dropped_full = 0;   ///< send() while the TX queue was full
    std::uint32_t tx_invalid = 0;        ///< malformed frames refused by send()
    std::uint32_t rx_overruns = 0;       ///< frames lost because the RX queue overflowed
    std::uint32_t rx_error_frames = 0;   ///< bus error frames observed
    std::uint32_t rx_invalid = 0;        ///< malformed frames discarded on receive
    std::uint32_t io_errors = 0;         ///< other driver/OS errors
};

class CanPort {
public:
    /// Queue one frame for transmission. Never blocks.
    virtual CanStatus send(const CanFrame& frame) = 0;
    /// Take the next received frame if one is pending. Never blocks.
    virtual CanStatus receive(CanFrame& out) = 0;
    /// receive() from what the port already holds, where it can tell without asking the
    /// driver: a port that reads the bus in batches serves its batch and says Empty when it
    /// is used up, without the system call that would find the socket empty; the wait that
    /// follows (receive_until) reads the bus. Frames are never skipped or reordered by it.
    /// Default: receive().
    virtual CanStatus receive_buffered(CanFrame& out) { return receive(out); }
    /// Take the next frame, waiting at most until deadline_ns on this port's clock.
    virtual CanStatus receive_until(CanFrame& out, TimeNs deadline_ns) = 0;
    /// receive_until() for a caller that has just read this port's clock (now_ns): a port may
    /// take it instead of reading the clock itself before it waits (under User-Mode Linux a
    /// clock read is a system call); a wait then ends at most that read's age late.
    virtual CanStatus receive_until_from(CanFrame& out, TimeNs now_ns, TimeNs deadline_ns) {
        (void)now_ns;
        return receive_until(out, deadline_ns);
    }
    /// Replace the acceptance filters (frames matching any filter pass).
    /// count == 0 accepts every frame.
    virtual CanStatus set_filters(const CanFilter* filters, std::size_t count) = 0;
    virtual CanErrorCounters counters() const = 0;

protected:
    // Not virtual: ports and clocks are never deleted through the seam, and a virtual
    // destructor would link operator delete into heap-free images.
    ~CanPort() = default;
};

}  // namespace hal
