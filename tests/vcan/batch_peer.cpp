// The batched SocketCanPort over a real vcan0, two processes in lockstep like the mission:
//   batch_peer master IFACE TICKS READY_FILE   per tick: kData frames, a foreign frame, an RTR
//                                              frame, then SYNC, in two send calls; waits for
//                                              the follower's ACK; at the end a bus-off and a
//                                              restart error frame, each followed by a SYNC
//   batch_peer follower IFACE TICKS READY_FILE wakes on SYNC only, drains with recvmmsg()
// The follower (accepting every frame, like the monitor and the simulator) fails unless every
// tick's frames come in send order before its SYNC, the RTR ones are counted invalid and
// never returned, it slept at most twice per tick and read its data socket once per tick
// (counted, not timed), read the clock once per wait except for the first wait of
// a tick, which starts from the reading the caller passed (receive_until_from), and the error frames give
// bus-off (its send refused and counted) and then a recovery (its send goes out again).
// The master fails unless its ticks went out in one send call each.
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "hal/linux/posix_clock.hpp"
#include "hal/linux/socketcan_port.hpp"

namespace {

constexpr std::uint32_t kSyncId = 0x010u;
constexpr std::uint32_t kDataBase = 0x300u;  // the follower's family: 0x300..0x31F
constexpr std::uint32_t kForeignId = 0x400u;
constexpr std::uint32_t kAckId = 0x020u;
constexpr int kData = 40;
constexpr hal::TimeNs kTimeoutNs = 30 * hal::kNsPerS;

// The port's clock, its reads counted.
class CountingClock final : public hal::Clock {
public:
    hal::TimeNs now_ns() const override {
        ++reads;
        return clock_.now_ns();
    }
    void sleep_until_ns(hal::TimeNs deadline_ns) override { clock_.sleep_until_ns(deadline_ns); }
    mutable std::uint32_t reads = 0;

private:
    hal::lnx::PosixClock clock_;
};

int fail(const char* what, long tick) {
    std::fprintf(stderr, "batch_peer: FAIL at tick %ld: %s\n", tick, what);
    return 1;
}

hal::CanFrame frame(std::uint32_t id, std::uint32_t tick, std::uint8_t seq) {
    hal::CanFrame f;
    f.id = id;
    f.dlc = 5;
    std::memcpy(f.data, &tick, 4);
    f.data[4] = seq;
    return f;
}

/// A raw socket for what a port never sends: RTR and error frames (vcan passes them on).
int raw_socket(const char* iface) {
    const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(if_nametoindex(iface));
    if (fd < 0 || bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) return -1;
    return fd;
}

bool write_raw(int fd, canid_t id, std::uint8_t len, std::uint8_t d1 = 0) {
    can_frame k{};
    k.can_id = id;
    k.len = len;
    k.data[1] = d1;
    return ::write(fd, &k, sizeof k) == static_cast<ssize_t>(sizeof k);
}

int run_master(const char* iface, long ticks, const char* ready) {
    hal::lnx::PosixClock clock;
    hal::lnx::SocketCanPort port(iface, clock);
    const hal::CanFilter ack{kAckId, 0x7FFu, false};
    port.set_filters(&ack, 1);
    port.set_wake_filters(&ack, 1);
    port.set_tx_batching(true);
    const int raw = raw_socket(iface);
    if (!port.open() || raw < 0) return fail(port.last_error(), -1);
    for (int i = 0; i < 600 && access(ready, F_OK) != 0; ++i) usleep(50000);
    hal::CanFrame rx;
    for (long t = 0; t < ticks + 2; ++t) {
        port.flush();  // the SYNC still queued goes before what the raw socket writes
        if (t == ticks && !write_raw(raw, CAN_ERR_FLAG | CAN_ERR_BUSOFF, CAN_ERR_DLC)) return fail("error frame", t);
        if (t == ticks + 1 && !write_raw(raw, CAN_ERR_FLAG | CAN_ERR_RESTARTED, CAN_ERR_DLC)) return fail("error frame", t);
        if (t < ticks) {
            for (int i = 0; i < kData; ++i) port.send(frame(kDataBase + static_cast<std::uint32_t>(i % 32), static_cast<std::uint32_t>(t), static_cast<std::uint8_t>(i)));
            port.send(frame(kForeignId, static_cast<std::uint32_t>(t), 0));
            port.flush();
            if (!write_raw(raw, CAN_RTR_FLAG | kDataBase, 0)) return fail("RTR frame", t);
        }
        port.send(frame(kSyncId, static_cast<std::uint32_t>(t), 0));
        if (t == ticks) continue;  // bus-off: the follower cannot answer this one
        const hal::TimeNs deadline = clock.now_ns() + kTimeoutNs;
        hal::CanStatus st;
        while ((st = port.receive_until(rx, deadline)) == hal::CanStatus::Empty) {}
        if (st != hal::CanStatus::Ok || std::memcmp(rx.data, &t, 4) != 0) return fail("no ACK from the follower", t);
    }
    const hal::lnx::SocketCanIoStats& io = port.io_stats();
    std::printf("batch_peer master: %ld ticks, %u frames sent in %u send calls\n", ticks, port.counters().tx_frames,
                io.tx_syscalls);
    // The data of a tick goes in one call, its SYNC with the next wait: two per tick.
    if (io.tx_syscalls > static_cast<std::uint32_t>(2 * (ticks + 2))) return fail("more than two send calls per tick", ticks);
    ::close(raw);
    return 0;
}

int run_follower(const char* iface, long ticks, const char* ready) {
    hal::lnx::PosixClock clock;
    CountingClock port_clock;
    hal::lnx::SocketCanPort port(iface, port_clock);
    const hal::CanFilter sync{kSyncId, 0x7FFu, false};
    port.set_wake_filters(&sync, 1);
    port.set_tx_batching(true);
    if (!port.open()) return fail(port.last_error(), -1);
    std::FILE* r = std::fopen(ready, "w");
    if (r != nullptr) std::fclose(r);
    hal::CanFrame f;
    long foreign = 0;
    std::uint32_t hinted_waits = 0;  // first waits of a tick, which start from the caller's reading
    for (long t = 0; t < ticks + 2; ++t) {
        int seq = 0;
        const hal::TimeNs now = clock.now_ns();
        const hal::TimeNs deadline = now + kTimeoutNs;
        for (bool first = true;; first = false) {
            // As fleet::sim::NodeLoop does: what is already taken first (the batch, without a
            // system call), then the wait (from the caller's reading of the clock for the tick's
            // first one).
            hal::CanStatus st = port.receive_buffered(f);
            if (st == hal::CanStatus::Empty) {
                const std::uint32_t waits_before = port.io_stats().waits;
                st = first ? port.receive_until_from(f, now, deadline) : port.receive_until(f, deadline);
                if (first && port.io_stats().waits > waits_before) ++hinted_waits;
            }
            if (st == hal::CanStatus::Empty) continue;
            if (st != hal::CanStatus::Ok) return fail("timeout or error before SYNC", t);
            std::uint32_t tick = 0;
            std::memcpy(&tick, f.data, 4);
            if (tick != static_cast<std::uint32_t>(t)) return fail("a frame of another tick", t);
            if (f.id == kSyncId) break;
            if (f.id == kForeignId) {
                if (seq != kData) return fail("the foreign frame out of order", t);
                ++foreign;
                continue;
            }
            if (t >= ticks || f.data[4] != seq || f.id != kDataBase + static_cast<std::uint32_t>(seq % 32)) {
                return fail("frame lost or out of order", t);
            }
            ++seq;
        }
        if (t < ticks && seq != kData) return fail("SYNC before the tick's frames", t);
        const hal::lnx::CanErrorStats& e = port.error_stats();
        const hal::CanStatus ack = port.send(frame(kAckId, static_cast<std::uint32_t>(t), 0));
        if (t == ticks) {  // after the bus-off error frame
            if (e.state != hal::lnx::CanControllerState::BusOff || e.bus_off_events != 1) return fail("bus-off not seen", t);
            if (ack != hal::CanStatus::TxFull || e.tx_dropped_bus_off != 1) return fail("a send while bus-off was not refused", t);
        } else if (t == ticks + 1) {  // after the restart
            if (e.state != hal::lnx::CanControllerState::ErrorActive || e.bus_off_recoveries != 1 || e.restarts != 1) {
                return fail("no recovery after the restart", t);
            }
            if (ack != hal::CanStatus::Ok) return fail("send refused after the recovery", t);
        }
    }
    port.flush();
    const hal::CanErrorCounters c = port.counters();
    const hal::lnx::SocketCanIoStats& io = port.io_stats();
    std::printf("batch_peer follower: %ld ticks, %u frames in %u recvmmsg calls, %u waits, %u wake frames, %u RTR "
                "frames counted invalid, %u error frames, state %s\n",
                ticks + 2, c.rx_frames, io.rx_syscalls, io.waits, io.wake_frames, c.rx_invalid, c.rx_error_frames,
                hal::lnx::controller_state_name(port.error_stats().state));
    if (c.rx_invalid != static_cast<std::uint32_t>(ticks)) return fail("RTR frames not counted invalid", ticks);
    if (foreign != ticks) return fail("foreign frames lost", ticks);
    if (c.rx_error_frames != 2) return fail("error frames not counted", ticks);
    if (c.rx_overruns != 0) return fail("kernel drops", ticks);
    // One sleep per tick; a second one when the SYNC reached the wake socket first.
    if (io.waits > static_cast<std::uint32_t>(2 * (ticks + 2))) return fail("more than two waits per tick", ticks);
    // One read takes a tick's frames (they fit one batch, so it comes back short: the socket
    // had no more). Then receive_buffered() says Empty without a read and receive_until()
    // waits at once: reads <= ticks, plus a few for the error frames. A read that finds the
    // socket empty before each wait would double that.
    if (io.rx_syscalls > static_cast<std::uint32_t>(ticks + 2) + static_cast<std::uint32_t>(ticks / 20)) {
        return fail("more data-socket reads than one per tick", ticks);
    }
    // The port reads its clock before each wait, except before a first one of a tick.
    std::printf("batch_peer follower: %u clock reads by the port for %u waits, %u of them from the caller's reading\n",
                port_clock.reads, io.waits, hinted_waits);
    if (hinted_waits == 0 || port_clock.reads != io.waits - hinted_waits) {
        return fail("the port read its clock before a wait that had the caller's reading", ticks);
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 5) {
        std::fprintf(stderr, "usage: batch_peer master|follower IFACE TICKS READY_FILE\n");
        return 2;
    }
    const long ticks = std::strtol(argv[3], nullptr, 10);
    if (std::strcmp(argv[1], "master") == 0) return run_master(argv[2], ticks, argv[4]);
    if (std::strcmp(argv[1], "follower") == 0) return run_follower(argv[2], ticks, argv[4]);
    return 2;
}
