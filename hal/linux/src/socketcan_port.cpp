#include "hal/linux/socketcan_port.hpp"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>

#include "hal/linux/socketcan_filter.hpp"
#include "hal/linux/socketcan_error.hpp"

namespace hal::lnx {

namespace {

// strerror_r comes in a GNU (returns char*) and an XSI (returns int) flavour;
// overloads pick the right one. strerror() itself is not thread-safe.
[[maybe_unused]] const char* pick_error_text(const char* gnu_result, const char*) { return gnu_result; }
[[maybe_unused]] const char* pick_error_text(int xsi_result, const char* buffer) {
    return xsi_result == 0 ? buffer : "unknown error";
}

}  // namespace

SocketCanPort::SocketCanPort(const char* interface_name, const hal::Clock& clock) : clock_(clock) {
    if (interface_name == nullptr) return;  // empty name, refused by open()
    const std::size_t len = strnlen(interface_name, IFNAMSIZ);
    name_too_long_ = len >= IFNAMSIZ;  // IFNAMSIZ includes the terminating NUL
    const std::size_t keep = name_too_long_ ? IFNAMSIZ - 1 : len;
    std::memcpy(name_, interface_name, keep);
    name_[keep] = '\0';
}

SocketCanPort::~SocketCanPort() { close(); }

bool SocketCanPort::fail_errno(const char* what, int err) {
    char text[96] = {};
    const char* reason = pick_error_text(strerror_r(err, text, sizeof text), text);
    std::snprintf(error_, sizeof error_, "%s: %s", what, reason);
    return false;
}

CanStatus SocketCanPort::io_error(const char* what, int err) {
    ++counters_.io_errors;
    char where[64] = {};
    std::snprintf(where, sizeof where, "%s on %s", what, name_);
    fail_errno(where, err);
    return CanStatus::IoError;
}

CanStatus SocketCanPort::not_open(const char* what) {
    ++counters_.io_errors;
    std::snprintf(error_, sizeof error_, "%s on %s: port not open", what, name_);
    return CanStatus::IoError;
}

bool SocketCanPort::open() {
    if (fd_ >= 0) return true;
    if (name_too_long_) {
        std::snprintf(error_, sizeof error_, "interface name '%s...' is longer than %d characters (IFNAMSIZ)",
                      name_, IFNAMSIZ - 1);
        return false;
    }
    if (name_[0] == '\0') {
        std::snprintf(error_, sizeof error_, "interface name is empty");
        return false;
    }
    // Resolve the name first: it works without CAN in the kernel, so a typo is
    // reported as such everywhere.
    const unsigned int ifindex = if_nametoindex(name_);
    if (ifindex == 0) {
        char what[48] = {};
        std::snprintf(what, sizeof what, "interface %s", name_);
        return fail_errno(what, errno);
    }
    const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (fd < 0) return fail_errno("socket(PF_CAN)", errno);

    // Error frames are counted, never returned (see receive()).
    const can_err_mask_t err_mask = kErrorFrameMask;
    const int one = 1;
    char what[64] = {};
    bool ok = true;
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0) {
        std::snprintf(what, sizeof what, "setsockopt(CAN_RAW_ERR_FILTER) on %s", name_);
        ok = fail_errno(what, errno);
    } else if (setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) != 0) {
        std::snprintf(what, sizeof what, "setsockopt(SO_RXQ_OVFL) on %s", name_);
        ok = fail_errno(what, errno);
    }
    if (ok && rx_buffer_bytes_ > 0) {
        // FORCE lifts net.core.rmem_max when privileged; otherwise the capped request stands.
        const int bytes = static_cast<int>(rx_buffer_bytes_);
        if (setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &bytes, sizeof bytes) != 0 &&
            setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes) != 0) {
            std::snprintf(what, sizeof what, "setsockopt(SO_RCVBUF) on %s", name_);
            ok = fail_errno(what, errno);
        }
    }
    if (!ok) {
        ::close(fd);
        return false;
    }
    fd_ = fd;
    // Filters go in before bind() so no unfiltered frame is ever queued.
    if (!install_filters()) {
        close();
        return false;
    }
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(ifindex);
    if (bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
        const int err = errno;
        std::snprintf(what, sizeof what, "bind(%s)", name_);
        close();
        return fail_errno(what, err);
    }
    if (wake_filter_count_ > 0 && !open_wake_socket(ifindex)) {
        close();
        return false;
    }
    kernel_drops_seen_ = 0;
    wakes_heard_ = wakes_taken_ = 0;
    rx_next_ = rx_count_ = 0;
    error_[0] = '\0';
    return true;
}

bool SocketCanPort::open_wake_socket(unsigned int ifindex) {
    // A second socket that hears only what ends a phase: the process sleeps on it while
    // the tick's other frames queue up on the data socket (in send order, on every socket).
    const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (fd < 0) return fail_errno("socket(PF_CAN) for the wake socket", errno);
    can_filter kernel[kMaxWakeFilters] = {};
    for (std::size_t i = 0; i < wake_filter_count_; ++i) kernel[i] = to_kernel_filter(wake_filters_[i]);
    const can_err_mask_t err_mask = kStateErrorMask;
    char what[80] = {};
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(ifindex);
    const auto len = static_cast<socklen_t>(wake_filter_count_ * sizeof(can_filter));
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, kernel, len) != 0) {
        std::snprintf(what, sizeof what, "setsockopt(CAN_RAW_FILTER) on the wake socket of %s", name_);
    } else if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0) {
        std::snprintf(what, sizeof what, "setsockopt(CAN_RAW_ERR_FILTER) on the wake socket of %s", name_);
    } else if (bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
        std::snprintf(what, sizeof what, "bind(%s) of the wake socket", name_);
    } else {
        wake_fd_ = fd;
        return true;
    }
    const int err = errno;
    ::close(fd);
    return fail_errno(what, err);
}

void SocketCanPort::close() {
    if (fd_ >= 0 && tx_count_ > 0) flush();
    tx_count_ = 0;
    if (fd_ >= 0) ::close(fd_);
    if (wake_fd_ >= 0) ::close(wake_fd_);
    fd_ = wake_fd_ = -1;
}

CanStatus SocketCanPort::set_wake_filters(const CanFilter* filters, std::size_t count) {
    if (count > kMaxWakeFilters) return CanStatus::TooMany;
    if (count > 0 && filters == nullptr) return CanStatus::Invalid;
    for (std::size_t i = 0; i < count; ++i) {
        // A wake filter that accepts everything would wake on every frame: refused.
        if (!filter_is_valid(filters[i]) || filters[i].mask == 0) return CanStatus::Invalid;
    }
    if (fd_ >= 0) return CanStatus::IoError;  // the wake socket is made by open()
    for (std::size_t i = 0; i < count; ++i) wake_filters_[i] = filters[i];
    wake_filter_count_ = count;
    return CanStatus::Ok;
}

bool SocketCanPort::is_wake_frame(const can_frame& k) const {
    if ((k.can_id & CAN_ERR_FLAG) != 0) return (k.can_id & kStateErrorMask) != 0;
    CanFrame f;
    f.extended = (k.can_id & CAN_EFF_FLAG) != 0;
    f.id = k.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
    for (std::size_t i = 0; i < wake_filter_count_; ++i) {
        if (filter_accepts(wake_filters_[i], f)) return true;
    }
    return false;
}

bool SocketCanPort::install_filters() {
    can_filter kernel[kMaxFilters] = {};
    std::size_t n = filter_count_;
    for (std::size_t i = 0; i < n; ++i) kernel[i] = to_kernel_filter(filters_[i]);
    if (n == 0) n = 1;  // an empty CAN_RAW_FILTER would accept nothing; {0, 0} accepts all
    const auto len = static_cast<socklen_t>(n * sizeof(can_filter));
    if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, kernel, len) != 0) {
        char what[64] = {};
        std::snprintf(what, sizeof what, "setsockopt(CAN_RAW_FILTER) on %s", name_);
        return fail_errno(what, errno);
    }
    return true;
}

CanStatus SocketCanPort::set_filters(const CanFilter* filters, std::size_t count) {
    if (count > kMaxFilters) return CanStatus::TooMany;
    if (count > 0 && filters == nullptr) return CanStatus::Invalid;
    for (std::size_t i = 0; i < count; ++i) {
        if (!filter_is_valid(filters[i])) return CanStatus::Invalid;
    }
    for (std::size_t i = 0; i < count; ++i) filters_[i] = filters[i];
    filter_count_ = count;
    if (fd_ < 0) return CanStatus::Ok;  // installed by open()
    if (!install_filters()) {
        ++counters_.io_errors;
        return CanStatus::IoError;
    }
    return CanStatus::Ok;
}

CanStatus SocketCanPort::send(const CanFrame& frame) {
    if (!frame_is_valid(frame)) {
        ++counters_.tx_invalid;
        return CanStatus::Invalid;
    }
    if (fd_ < 0) return not_open("send");
    if (errors_.state == CanControllerState::BusOff) {
        // Off the bus the frame would only go out stale after the restart: dropped now.
        ++counters_.tx_dropped_full;
        ++errors_.tx_dropped_bus_off;
        return CanStatus::TxFull;
    }
    if (!tx_batching_) return send_now(frame);
    if (tx_count_ == kTxBatch) flush();  // failures are counted per frame
    can_frame& k = tx_frames_[tx_count_++];
    k = can_frame{};
    k.can_id = frame.id | (frame.extended ? CAN_EFF_FLAG : 0u);
    k.len = frame.dlc;
    std::memcpy(k.data, frame.data, frame.dlc);
    return CanStatus::Ok;
}

CanStatus SocketCanPort::send_now(const CanFrame& frame) {
    can_frame k{};
    k.can_id = frame.id | (frame.extended ? CAN_EFF_FLAG : 0u);
    k.len = frame.dlc;
    std::memcpy(k.data, frame.data, frame.dlc);
    for (;;) {
        ++io_.tx_syscalls;
        const ssize_t n = ::write(fd_, &k, sizeof k);
        if (n == static_cast<ssize_t>(sizeof k)) {
            ++counters_.tx_frames;
            return CanStatus::Ok;
        }
        if (n >= 0) return io_error("short write", EIO);
        const int err = errno;
        if (err == EINTR) continue;
        // Full queue: drop now rather than stall the control step.
        if (err == EAGAIN || err == EWOULDBLOCK || err == ENOBUFS) {
            ++counters_.tx_dropped_full;
            return CanStatus::TxFull;
        }
        return io_error("write", err);
    }
}

CanStatus SocketCanPort::flush() {
    if (tx_count_ == 0) return CanStatus::Ok;
    if (fd_ < 0) {
        tx_count_ = 0;
        return not_open("flush");
    }
    for (std::size_t i = 0; i < tx_count_; ++i) {
        tx_iov_[i] = iovec{&tx_frames_[i], sizeof(can_frame)};
        tx_msgs_[i] = mmsghdr{};
        tx_msgs_[i].msg_hdr.msg_iov = &tx_iov_[i];
        tx_msgs_[i].msg_hdr.msg_iovlen = 1;
    }
    CanStatus result = CanStatus::Ok;
    std::size_t done = 0;
    while (done < tx_count_) {
        const auto rest = static_cast<unsigned int>(tx_count_ - done);
        ++io_.tx_syscalls;
        const int n = ::sendmmsg(fd_, &tx_msgs_[done], rest, MSG_DONTWAIT);
        if (n > 0) {
            // A signal or a full queue may end the call early: the rest is sent next round.
            counters_.tx_frames += static_cast<std::uint32_t>(n);
            if (tx_count_ > 1) io_.tx_batched += static_cast<std::uint32_t>(n);
            done += static_cast<std::size_t>(n);
            continue;
        }
        const int err = n < 0 ? errno : EIO;
        if (err == EINTR) continue;
        // The first frame of the rest was refused: counted like send() would, then the next.
        CanStatus st = CanStatus::TxFull;
        if (err == EAGAIN || err == EWOULDBLOCK || err == ENOBUFS) {
            ++counters_.tx_dropped_full;
        } else {
            st = io_error("sendmmsg", err);
        }
        if (result == CanStatus::Ok) result = st;
        ++done;
    }
    tx_count_ = 0;
    return result;
}

bool SocketCanPort::refill(CanStatus& status) {
    rx_next_ = rx_count_ = 0;
    for (std::size_t i = 0; i < kRxBatch; ++i) {
        rx_iov_[i] = iovec{&rx_frames_[i], sizeof(can_frame)};
        rx_msgs_[i] = mmsghdr{};
        rx_msgs_[i].msg_hdr.msg_iov = &rx_iov_[i];
        rx_msgs_[i].msg_hdr.msg_iovlen = 1;
        rx_msgs_[i].msg_hdr.msg_control = rx_control_[i];
        rx_msgs_[i].msg_hdr.msg_controllen = kControlBytes;
    }
    for (;;) {
        ++io_.rx_syscalls;
        // Non-blocking: returns what is queued (up to kRxBatch). Frames it has taken are
        // returned even if a signal comes, so nothing taken from the socket is lost.
        const int n = ::recvmmsg(fd_, rx_msgs_, static_cast<unsigned int>(kRxBatch), MSG_DONTWAIT, nullptr);
        if (n > 0) {
            rx_count_ = static_cast<std::size_t>(n);
            rx_took_all_ = rx_count_ < kRxBatch;  // a short batch: the socket had no more
            return true;
        }
        const int err = n < 0 ? errno : EAGAIN;
        if (err == EINTR) continue;
        rx_took_all_ = err == EAGAIN || err == EWOULDBLOCK;  // found empty
        status = rx_took_all_ ? CanStatus::Empty : io_error("recvmmsg", err);
        return false;
    }
}

CanStatus SocketCanPort::receive(CanFrame& out) {
    if (fd_ < 0) return not_open("receive");
    if (tx_count_ > 0) flush();  // what the step queued goes out before the next wait
    for (;;) {
        const CanStatus ring = take_from_ring(out);
        if (ring != CanStatus::Empty) return ring;
        CanStatus status = CanStatus::Empty;
        if (!refill(status)) return status;
    }
}

CanStatus SocketCanPort::receive_buffered(CanFrame& out) {
    if (fd_ < 0) return not_open("receive");
    if (tx_count_ > 0) flush();  // as receive(): what the step queued goes out first
    return take_from_ring(out);
}

CanStatus SocketCanPort::take_from_ring(CanFrame& out) {
    while (rx_next_ < rx_count_) {
        const mmsghdr& m = rx_msgs_[rx_next_];
        const can_frame& k = rx_frames_[rx_next_];
        ++rx_next_;
        // The kernel reports its cumulative drop count for this socket with
        // every frame; only the increase since the last frame is new.
        const msghdr* hdr = &m.msg_hdr;
        for (cmsghdr* c = CMSG_FIRSTHDR(hdr); c != nullptr; c = CMSG_NXTHDR(const_cast<msghdr*>(hdr), c)) {
            if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL &&
                c->cmsg_len >= CMSG_LEN(sizeof(std::uint32_t))) {
                std::uint32_t drops = 0;
                std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
                if (drops != kernel_drops_seen_) {
                    counters_.rx_overruns += drops - kernel_drops_seen_;  // wraps correctly
                    // A dropped wake frame would leave the two sockets' counts apart for good.
                    wakes_taken_ = wakes_heard_;
                }
                kernel_drops_seen_ = drops;
            }
        }
        if (m.msg_len != sizeof k || (hdr->msg_flags & MSG_TRUNC) != 0) {
            ++counters_.rx_invalid;
            continue;
        }
        if ((k.can_id & CAN_ERR_FLAG) != 0) {
            ++counters_.rx_error_frames;
            account_error_frame(k, errors_);
            if (wake_fd_ >= 0 && is_wake_frame(k)) ++wakes_taken_;
            continue;
        }
        if ((k.can_id & CAN_RTR_FLAG) != 0 || k.len > kCanMaxDlc) {
            ++counters_.rx_invalid;
            continue;
        }
        if (wake_fd_ >= 0 && is_wake_frame(k)) ++wakes_taken_;
        out = CanFrame{};
        out.extended = (k.can_id & CAN_EFF_FLAG) != 0;
        out.id = k.can_id & (out.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
        out.dlc = k.len;
        std::memcpy(out.data, k.data, k.len);
        ++counters_.rx_frames;
        return CanStatus::Ok;
    }
    return CanStatus::Empty;
}

bool SocketCanPort::drain_wake_socket() {
    // As many as a tick can bring in one read: the time master hears a wake frame from every
    // node per tick (its setpoints), 41 in the paper's fleet.
    constexpr std::size_t kWakeBatch = kRxBatch;
    can_frame k[kWakeBatch] = {};
    iovec iov[kWakeBatch];
    mmsghdr m[kWakeBatch];
    for (;;) {
        for (std::size_t i = 0; i < kWakeBatch; ++i) {
            iov[i] = iovec{&k[i], sizeof(can_frame)};
            m[i] = mmsghdr{};
            m[i].msg_hdr.msg_iov = &iov[i];
            m[i].msg_hdr.msg_iovlen = 1;
        }
        const int n = ::recvmmsg(wake_fd_, m, static_cast<unsigned int>(kWakeBatch), MSG_DONTWAIT, nullptr);
        if (n > 0) {
            wakes_heard_ += static_cast<std::uint32_t>(n);
            io_.wake_frames += static_cast<std::uint32_t>(n);
            if (static_cast<std::size_t>(n) < kWakeBatch) return true;
            continue;
        }
        const int err = n < 0 ? errno : EAGAIN;
        if (err == EINTR) continue;
        if (err == EAGAIN || err == EWOULDBLOCK) return true;
        io_error("recvmmsg (wake socket)", err);
        return false;
    }
}

CanStatus SocketCanPort::receive_until(CanFrame& out, TimeNs deadline_ns) {
    return wait_for_frame(out, nullptr, deadline_ns);
}

CanStatus SocketCanPort::receive_until_from(CanFrame& out, TimeNs now_ns, TimeNs deadline_ns) {
    return wait_for_frame(out, &now_ns, deadline_ns);
}

CanStatus SocketCanPort::wait_for_frame(CanFrame& out, const TimeNs* caller_now_ns, TimeNs deadline_ns) {
    if (fd_ < 0) return not_open("receive_until");
    // The last read took all the socket had (found it empty, or came back short) and the ring
    // is used up: wait first (see the header).
    for (bool skip_read = rx_took_all_ && rx_next_ == rx_count_;; skip_read = false) {
        if (skip_read) {
            if (tx_count_ > 0) flush();  // as receive() would: what the step queued goes out first
        } else {
            const CanStatus status = receive(out);
            if (status != CanStatus::Empty) return status;
        }
        // The caller's reading serves the first wait; after a wait the clock is read.
        const TimeNs now = caller_now_ns != nullptr ? *caller_now_ns : clock_.now_ns();
        caller_now_ns = nullptr;
        if (now >= deadline_ns) return CanStatus::Timeout;
        const TimeNs left = deadline_ns - now;
        timespec timeout{};
        timeout.tv_sec = static_cast<time_t>(left / kNsPerS);
        timeout.tv_nsec = static_cast<long>(left % kNsPerS);
        // Sleep on the wake socket unless it has heard a frame the data socket has not
        // given yet (then that frame is on its way there: wait for it on the data socket).
        const bool on_wake = wake_fd_ >= 0 && wakes_heard_ <= wakes_taken_;
        pollfd p{on_wake ? wake_fd_ : fd_, POLLIN, 0};
        ++io_.waits;
        const int rc = ::ppoll(&p, 1, &timeout, nullptr);
        if (rc < 0) {
            const int err = errno;
            // A signal (Ctrl-C, TERM): return, so the caller sees its stop flag at once.
            if (err == EINTR) return CanStatus::Empty;
            return io_error("ppoll", err);
        }
        if (rc > 0 && (p.revents & (POLLERR | POLLHUP | POLLNVAL)) != 0) {
            // e.g. the interface went down: report it instead of spinning.
            const CanStatus again = receive(out);
            if (again != CanStatus::Empty) return again;
            int err = 0;
            socklen_t len = sizeof err;
            getsockopt(p.fd, SOL_SOCKET, SO_ERROR, &err, &len);
            return io_error("ppoll", err != 0 ? err : EIO);
        }
        if (on_wake && rc > 0 && !drain_wake_socket()) return CanStatus::IoError;
    }
}

}  // namespace hal::lnx
