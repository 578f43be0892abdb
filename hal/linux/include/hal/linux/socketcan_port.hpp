#pragma once
// hal::CanPort over a Linux SocketCAN raw socket (vcan0, can0, ...).
// Non-blocking socket: send() and receive() never block a control step;
// receive_until() waits in ppoll() up to an absolute deadline of the clock.
// Frames are read in batches (recvmmsg into an internal ring that receive() serves) and,
// when enabled, sent in batches (sendmmsg); with wake filters, receive_until() sleeps on
// a second socket that hears only the frames that end a phase (SIM_Sync for a node), so
// a process wakes once per tick instead of once per frame.
// Errors are return codes, counters and a text in last_error(); nothing throws.
#include <linux/can.h>
#include <net/if.h>
#include <sys/socket.h>

#include <cstddef>
#include <cstdint>

#include "hal/can_frame.hpp"
#include "hal/can_port.hpp"
#include "hal/clock.hpp"
#include "hal/linux/socketcan_error.hpp"
#include "hal/time.hpp"

namespace hal::lnx {

/// System calls and waits of a port (monotonic): what a tick costs in the kernel.
struct SocketCanIoStats {
    std::uint32_t rx_syscalls = 0;    ///< recvmmsg() calls on the data socket
    std::uint32_t tx_syscalls = 0;    ///< sendmmsg() / write() calls
    std::uint32_t waits = 0;          ///< ppoll() calls (each one a possible sleep)
    std::uint32_t wake_frames = 0;    ///< frames heard on the wake socket
    std::uint32_t tx_batched = 0;     ///< frames that went out in a batch of two or more
};

class SocketCanPort final : public hal::CanPort {
public:
    static constexpr std::size_t kMaxFilters = 16;      ///< same limit as the loopback port
    static constexpr std::size_t kMaxWakeFilters = 4;   ///< frames that end a phase
    static constexpr std::size_t kRxBatch = 64;         ///< frames per recvmmsg()
    static constexpr std::size_t kTxBatch = 64;         ///< frames queued before a forced flush
    static constexpr std::size_t kErrorTextSize = 160;  ///< last_error() buffer, incl. NUL

    /// Copies the name (no allocation); does not touch the OS until open().
    /// The clock must be a real-time clock (PosixClock) that outlives the port:
    /// receive_until() waits for it to reach the deadline.
    SocketCanPort(const char* interface_name, const hal::Clock& clock);
    /// Sends what is queued, closes the sockets.
    ~SocketCanPort();
    SocketCanPort(const SocketCanPort&) = delete;
    SocketCanPort& operator=(const SocketCanPort&) = delete;

    /// Opens a CAN_RAW socket (non-blocking) bound to the interface, with error
    /// frames, kernel drop counts (SO_RXQ_OVFL) and the current filters
    /// enabled, and the wake socket if wake filters are set. False on any failure,
    /// with the reason in last_error(); the port then stays closed and every call
    /// returns IoError. True if already open.
    bool open();
    /// Kernel receive buffer to request at open() (0 = the system default). A node that
    /// may be descheduled for a while sizes it to hold the frames of that while.
    void set_receive_buffer_bytes(std::size_t bytes) { rx_buffer_bytes_ = bytes; }
    /// Sends what is queued, closes the sockets (idempotent).
    void close();
    bool is_open() const { return fd_ >= 0; }
    /// Last failure as text ("" if none), e.g. "interface vcan0: No such device".
    /// Valid until the next failing call on this port.
    const char* last_error() const { return error_; }
    const char* interface_name() const { return name_; }

    /// Without TX batching: write() of one frame. Invalid (tx_invalid) if malformed;
    /// TxFull (tx_dropped_full) if the kernel queue is full (EAGAIN/ENOBUFS); IoError
    /// (io_errors) for anything else or a closed port. One syscall.
    /// With TX batching: the frame is queued (Ok) and goes out, in order, with the next
    /// flush(): every receive call, a full queue (kTxBatch) or close(). A frame the kernel
    /// refuses then is counted as above (tx_dropped_full, io_errors) and the rest still go.
    CanStatus send(const CanFrame& frame) override;
    /// Next received data frame from the ring, refilled by one non-blocking recvmmsg()
    /// of up to kRxBatch frames when empty (Empty when the socket has none). Error
    /// frames are counted (rx_error_frames and error_stats()), RTR/oversize frames
    /// rx_invalid; neither is returned. Kernel drops (SO_RXQ_OVFL) are added to
    /// rx_overruns; the kernel reports them with the next frame received after the drop.
    CanStatus receive(CanFrame& out) override;
    /// The next frame of the ring only (no read; queued frames are sent first, as by
    /// receive()): Empty when the ring is used up.
    CanStatus receive_buffered(CanFrame& out) override;
    /// receive(), waiting in ppoll() with the time left until deadline_ns on the clock;
    /// Timeout once the deadline has passed with nothing received. With wake filters it
    /// sleeps on the wake socket, not the data socket: it returns frames as soon as a wake
    /// frame has been heard (everything sent before it is queued by then) or at the
    /// deadline, whichever is first. When the last read of the data socket found it empty
    /// and nothing was taken since (the caller's receive() a moment ago), or returned fewer
    /// frames than a batch (it took all the socket had) and all of them have been taken, it
    /// goes straight to the wait: one system call less per wait, which the wait makes up for
    /// (the data socket's poll returns at once for a frame that came meanwhile; the wake
    /// socket's for a wake frame, the frames that end the wait anyway, and everything that
    /// came before the wake frame is then read in order ahead of it).
    CanStatus receive_until(CanFrame& out, TimeNs deadline_ns) override;
    CanStatus receive_until_from(CanFrame& out, TimeNs now_ns, TimeNs deadline_ns) override;
    /// Installs the filters with CAN_RAW_FILTER (see to_kernel_filter()); on a
    /// closed port they are stored and installed by open(). TooMany above
    /// kMaxFilters; Invalid for a null array or id/mask wider than 29 bits;
    /// IoError if the kernel refuses. count 0 accepts every frame.
    CanStatus set_filters(const CanFilter* filters, std::size_t count) override;
    CanErrorCounters counters() const override { return counters_; }

    /// The frames that end a phase (at most kMaxWakeFilters; they must also pass the data
    /// filters). Set before open(); count 0 (default): receive_until() waits on the data
    /// socket. Bus-off, restart and controller-state error frames wake as well.
    CanStatus set_wake_filters(const CanFilter* filters, std::size_t count);
    /// TX batching on or off (off by default; set before the first send()).
    void set_tx_batching(bool on) { tx_batching_ = on; }
    /// Sends the queued frames in as few sendmmsg() calls as possible (retried on EINTR,
    /// so a signal loses no frame). Ok, or the first failure's status (counted per frame).
    CanStatus flush();
    std::size_t tx_queued() const { return tx_count_; }

    const SocketCanIoStats& io_stats() const { return io_; }
    /// Controller state and events from the error frames (bus-off, passive, warning,
    /// restarts, protocol/ACK/arbitration errors); see socketcan_error.hpp.
    const CanErrorStats& error_stats() const { return errors_; }

private:
    /// receive_until(); caller_now_ns, when given, is the time for the first wait.
    CanStatus wait_for_frame(CanFrame& out, const TimeNs* caller_now_ns, TimeNs deadline_ns);
    /// Formats "<what>: <strerror(err)>" into error_ and returns false.
    bool fail_errno(const char* what, int err);
    bool install_filters();
    bool open_wake_socket(unsigned int ifindex);
    /// One recvmmsg() into the ring; false when the socket had nothing (or on error: status).
    bool refill(CanStatus& status);
    /// The next data frame of the ring (error and invalid frames counted, not returned);
    /// Empty when the ring is used up.
    CanStatus take_from_ring(CanFrame& out);
    /// Reads and counts what the wake socket holds; false on an error.
    bool drain_wake_socket();
    bool is_wake_frame(const can_frame& k) const;
    CanStatus send_now(const CanFrame& frame);
    /// Counts io_errors, records "<what> on <ifname>: <reason>", returns IoError.
    CanStatus io_error(const char* what, int err);
    CanStatus not_open(const char* what);

    const hal::Clock& clock_;
    char name_[IFNAMSIZ] = {};
    bool name_too_long_ = false;
    int fd_ = -1;
    int wake_fd_ = -1;
    CanFilter filters_[kMaxFilters] = {};
    std::size_t filter_count_ = 0;
    CanFilter wake_filters_[kMaxWakeFilters] = {};
    std::size_t wake_filter_count_ = 0;
    std::size_t rx_buffer_bytes_ = 0;
    std::uint32_t kernel_drops_seen_ = 0;  ///< last SO_RXQ_OVFL value, for the delta
    std::uint32_t wakes_heard_ = 0;        ///< wake frames read from the wake socket
    std::uint32_t wakes_taken_ = 0;        ///< wake frames read from the data socket

    // RX ring: one recvmmsg() fills it, receive() takes the frames in order.
    static constexpr std::size_t kControlBytes = CMSG_SPACE(sizeof(std::uint32_t));
    can_frame rx_frames_[kRxBatch] = {};
    iovec rx_iov_[kRxBatch] = {};
    mmsghdr rx_msgs_[kRxBatch] = {};
    alignas(cmsghdr) unsigned char rx_control_[kRxBatch][kControlBytes] = {};
    std::size_t rx_next_ = 0, rx_count_ = 0;
    /// The last recvmmsg() of the data socket took all the socket had then: it returned
    /// nothing, or fewer than kRxBatch frames.
    bool rx_took_all_ = false;

    // TX queue for sendmmsg().
    bool tx_batching_ = false;
    can_frame tx_frames_[kTxBatch] = {};
    iovec tx_iov_[kTxBatch] = {};
    mmsghdr tx_msgs_[kTxBatch] = {};
    std::size_t tx_count_ = 0;

    CanErrorCounters counters_;
    CanErrorStats errors_;
    SocketCanIoStats io_;
    char error_[kErrorTextSize] = {};
};

}  // namespace hal::lnx
