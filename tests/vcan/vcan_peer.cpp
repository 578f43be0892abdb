// One side of the two-process vcan test, through the SocketCAN CanPort:
//   vcan_peer send    IFACE FRAMES SENT.json    sends the agreed sequence; writes what it sent
//   vcan_peer receive IFACE FRAMES READY_FILE   creates READY_FILE once listening, then
//                                               checks every frame against the sequence
// The receiver fails on any lost, reordered, garbled or unfiltered frame.
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "core/codec_status.hpp"
#include "core/inbox.hpp"
#include "exchange_sequence.hpp"
#include "fleet_can/catalogue.hpp"
#include "hal/linux/posix_clock.hpp"
#include "hal/linux/socketcan_port.hpp"

namespace {

using fleet::core::CodecStatus;
using fleet::vcan_test::ExchangeSequence;
using fleet::vcan_test::SequenceItem;

constexpr hal::TimeNs kReceiveTimeoutNs = 10 * hal::kNsPerS;

bool open_port(hal::lnx::SocketCanPort& port) {
    if (port.open()) return true;
    std::fprintf(stderr, "vcan_peer: cannot open %s: %s\n", port.interface_name(), port.last_error());
    return false;
}

void write_sent_record(std::FILE* out, const hal::CanFrame& frame, bool first) {
    std::uint8_t instance = 0;
    const fleet::can::FamilyInfo* fam = fleet::can::find_family(frame.id, &instance);
    double v[fleet::can::kMaxSignalsPerFamily];
    std::uint8_t alive = 0;
    if (fam == nullptr || fam->decode_values(frame, v, alive, instance) != CodecStatus::Ok) return;
    std::fprintf(out, "%s{\"id\": %u, \"family\": \"%s\", \"alive\": %u, \"signals\": {", first ? "" : ",\n",
                 frame.id, fam->name, alive);
    for (std::size_t k = 0; k < fam->signal_count; ++k) {
        std::fprintf(out, "%s\"%s\": %.17g", k ? ", " : "", fam->signals[k].name, v[k]);
    }
    std::fprintf(out, "}}");
}

int run_sender(const char* iface, long count, const char* json_path) {
    hal::lnx::PosixClock clock;
    hal::lnx::SocketCanPort port(iface, clock);
    if (!open_port(port)) return 2;
    std::FILE* json = std::fopen(json_path, "w");
    if (json == nullptr) {
        std::perror("vcan_peer: sent record");
        return 2;
    }
    std::fprintf(json, "[\n");
    ExchangeSequence seq;
    long retries = 0;
    bool first = true;
    for (long k = 0; k < count; ++k) {
        const SequenceItem item = seq.next();
        hal::CanStatus st;
        // A full queue is back-pressure, not loss: wait and retry, counting it.
        while ((st = port.send(item.frame)) == hal::CanStatus::TxFull) {
            ++retries;
            clock.sleep_until_ns(clock.now_ns() + 200 * hal::kNsPerUs);
        }
        if (st != hal::CanStatus::Ok) {
            std::fprintf(stderr, "vcan_peer: send #%ld failed: %s\n", k, port.last_error());
            return 1;
        }
        if (!item.noise) {
            write_sent_record(json, item.frame, first);
            first = false;
        }
        // No faster than a real 1 Mbit/s bus carries 8-byte frames (~7400/s): 4 frames per 0.5 ms.
        if (k % 4 == 3) clock.sleep_until_ns(clock.now_ns() + 500 * hal::kNsPerUs);
    }
    std::fprintf(json, "\n]\n");
    std::fclose(json);
    std::printf("vcan_peer send: %ld frames on %s (%ld TX-full retries)\n", count, iface, retries);
    return 0;
}

int run_receiver(const char* iface, long count, const char* ready_path) {
    hal::lnx::PosixClock clock;
    hal::lnx::SocketCanPort port(iface, clock);
    // Kernel filters: exactly the three families of the sequence; the noise ID must never arrive.
    const hal::CanFilter filters[] = {
        {fleet::can::SimSync::kBaseId, 0x7FF},
        {fleet::can::UavState::kBaseId, 0x7E0},
        {fleet::can::UgvSetpoint::kBaseId, 0x7E0},
    };
    // Room for the whole exchange, so a receiver descheduled by a loaded host loses nothing.
    port.set_receive_buffer_bytes(32u << 20);
    if (port.set_filters(filters, 3) != hal::CanStatus::Ok || !open_port(port)) return 2;
    std::FILE* ready = std::fopen(ready_path, "w");
    if (ready == nullptr) return 2;
    std::fclose(ready);

    ExchangeSequence seq;
    fleet::core::Inbox<fleet::can::SimSync> sync_in;
    fleet::core::Inbox<fleet::can::UavState> uav_in;
    fleet::core::Inbox<fleet::can::UgvSetpoint> ugv_in;
    fleet::core::RejectCounters rejects;
    long expected_total = 0, received = 0, mismatched = 0, unfiltered = 0;
    for (long k = 0; k < count; ++k) {
        if (!seq.next().noise) ++expected_total;
    }
    ExchangeSequence expect;
    while (received < expected_total) {
        hal::CanFrame f;
        const hal::CanStatus st = port.receive_until(f, clock.now_ns() + kReceiveTimeoutNs);
        if (st == hal::CanStatus::Timeout) break;
        if (st != hal::CanStatus::Ok) {
            std::fprintf(stderr, "vcan_peer: receive failed: %s\n", port.last_error());
            return 1;
        }
        if (f.id == fleet::vcan_test::kNoiseId) {
            ++unfiltered;
            continue;
        }
        SequenceItem want;
        do want = expect.next(); while (want.noise);
        if (want.frame.id != f.id || want.frame.dlc != f.dlc || std::memcmp(want.frame.data, f.data, f.dlc) != 0) {
            if (++mismatched <= 5) {
                std::fprintf(stderr, "vcan_peer: frame %ld: got %03X, expected %03X\n", received, f.id, want.frame.id);
            }
        }
        if (decltype(sync_in)::owns(f)) sync_in.offer(f, rejects);
        else if (decltype(uav_in)::owns(f)) uav_in.offer(f, rejects);
        else if (decltype(ugv_in)::owns(f)) ugv_in.offer(f, rejects);
        ++received;
    }
    const hal::CanErrorCounters c = port.counters();
    const long lost = expected_total - received;
    std::printf("vcan_peer receive on %s: %ld/%ld frames, %ld lost, %ld out of sequence, %u E2E rejects, "
                "%ld unfiltered, %u kernel drops, %u error frames\n",
                iface, received, expected_total, lost, mismatched, rejects.total(), unfiltered, c.rx_overruns,
                c.rx_error_frames);
    if (rejects.total() > 0) {
        std::printf("vcan_peer: last reject: %s on %03X\n", fleet::core::codec_status_name(rejects.last_reason()),
                    rejects.last_id());
    }
    const bool ok = lost == 0 && mismatched == 0 && rejects.total() == 0 && unfiltered == 0 && c.rx_overruns == 0;
    return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 5) {
        std::fprintf(stderr, "usage: %s send IFACE FRAMES SENT.json | receive IFACE FRAMES READY_FILE\n", argv[0]);
        return 2;
    }
    const long count = std::strtol(argv[3], nullptr, 10);
    if (count <= 0) return 2;
    if (std::strcmp(argv[1], "send") == 0) return run_sender(argv[2], count, argv[4]);
    if (std::strcmp(argv[1], "receive") == 0) return run_receiver(argv[2], count, argv[4]);
    std::fprintf(stderr, "vcan_peer: unknown mode %s\n", argv[1]);
    return 2;
}
