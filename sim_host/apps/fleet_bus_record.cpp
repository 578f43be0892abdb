// fleet_bus_record IFACE > bus.log
// Records every frame on a SocketCAN interface in candump -L format ("(sec.usec) vcan0
// 123#DEADBEEF", kernel receive time stamps), like `candump -L`, but in batches: one blocking
// recvmmsg() takes up to 256 frames and the lines go out through a 1 MB stdio buffer, so a
// recorder that falls behind catches up at a few system calls per tick instead of three per
// frame. After a batch that emptied the socket it sleeps kIdleNs before it reads again: a
// blocked reader is woken by every frame that reaches the bus, so without the pause it would
// be switched in a dozen times per lockstep tick (about 5 000 voluntary switches over 300 ticks
// of the paper fleet, User-Mode Linux), and every switch there is expensive. The socket's
// 32 MB buffer holds minutes of the bus (the pause is skipped when the kernel grants less than
// 8 MB); the lines keep the kernel's receive time stamps, so the pause changes no byte of the
// log. Error frames are counted, not logged. SIGINT/SIGTERM: drains what the socket holds,
// flushes, exits 0.
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>

#include "candump/candump_format.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
constexpr unsigned kBatch = 256;
constexpr long kIdleNs = 20'000'000;  // 20 ms: at most ~160 frames of the paper fleet per pause
constexpr int kPauseBufferBytes = 8 << 20;  // holds 20 ms of frames even at 100 000 frames/s
char g_out_buffer[1u << 20];
}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: fleet_bus_record IFACE > bus.log\n");
        return 2;
    }
    const char* iface = argv[1];
    struct sigaction sa {};
    sa.sa_handler = [](int) { g_stop = 1; };
    sigaction(SIGINT, &sa, nullptr);  // no SA_RESTART: the blocking recvmmsg returns EINTR
    sigaction(SIGTERM, &sa, nullptr);
    const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
    const int one = 1, bytes = 32 << 20;
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(if_nametoindex(iface));
    if (fd < 0 || addr.can_ifindex == 0 || setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &one, sizeof one) != 0 ||
        (setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &bytes, sizeof bytes) != 0 &&
         setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes) != 0) ||
        bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
        std::fprintf(stderr, "fleet_bus_record: %s: %s\n", iface, std::strerror(errno));
        return 2;
    }
    // The pause only with a buffer that holds it: without privileges the kernel grants at most
    // rmem_max (about 200 KB by default, a few hundred frames), and the recorder then reads as
    // soon as a frame is there, as before.
    int granted = 0;
    socklen_t granted_len = sizeof granted;
    const bool pause = getsockopt(fd, SOL_SOCKET, SO_RCVBUF, &granted, &granted_len) == 0 && granted >= kPauseBufferBytes;
    std::setvbuf(stdout, g_out_buffer, _IOFBF, sizeof g_out_buffer);
    static can_frame frames[kBatch];
    static iovec iov[kBatch];
    static mmsghdr msgs[kBatch];
    alignas(cmsghdr) static unsigned char control[kBatch][CMSG_SPACE(sizeof(timeval))];
    unsigned long long recorded = 0, error_frames = 0;
    for (;;) {
        for (unsigned i = 0; i < kBatch; ++i) {
            iov[i] = iovec{&frames[i], sizeof(can_frame)};
            msgs[i] = mmsghdr{};
            msgs[i].msg_hdr.msg_iov = &iov[i];
            msgs[i].msg_hdr.msg_iovlen = 1;
            msgs[i].msg_hdr.msg_control = control[i];
            msgs[i].msg_hdr.msg_controllen = sizeof control[i];
        }
        // Blocks for the first frame only, then takes what is queued; once stopping, never blocks.
        const int n = ::recvmmsg(fd, msgs, kBatch, g_stop ? MSG_DONTWAIT : MSG_WAITFORONE, nullptr);
        if (n <= 0) {
            if (n < 0 && errno == EINTR) continue;
            if (g_stop || (n < 0 && errno != EAGAIN)) break;
            continue;
        }
        for (int i = 0; i < n; ++i) {
            const can_frame& k = frames[i];
            if ((k.can_id & CAN_ERR_FLAG) != 0) { ++error_frames; continue; }
            hal::TimeNs t = 0;
            for (cmsghdr* c = CMSG_FIRSTHDR(&msgs[i].msg_hdr); c != nullptr; c = CMSG_NXTHDR(&msgs[i].msg_hdr, c)) {
                if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMP) {
                    timeval tv{};
                    std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
                    t = static_cast<hal::TimeNs>(tv.tv_sec) * hal::kNsPerS + static_cast<hal::TimeNs>(tv.tv_usec) * hal::kNsPerUs;
                }
            }
            hal::CanFrame f;
            f.extended = (k.can_id & CAN_EFF_FLAG) != 0;
            f.id = k.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
            f.dlc = k.len > 8 ? 8 : k.len;
            std::memcpy(f.data, k.data, f.dlc);
            char line[fleet::sim::kCandumpLineMax];
            const std::size_t len = fleet::sim::format_candump_line(line, sizeof line, t, iface, f);
            if (len == 0) continue;
            line[len] = '\n';
            std::fwrite(line, 1, len + 1, stdout);
            ++recorded;
        }
        if (pause && static_cast<unsigned>(n) < kBatch && !g_stop) {
            const timespec idle{0, kIdleNs};
            nanosleep(&idle, nullptr);  // a signal cuts it short; the loop then drains and stops
        }
    }
    std::fflush(stdout);
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    std::fprintf(stderr, "fleet_bus_record: %llu frames recorded, %llu error frames, %ld voluntary and %ld "
                 "involuntary context switches\n", recorded, error_frames, usage.ru_nvcsw, usage.ru_nivcsw);
    return 0;
}
