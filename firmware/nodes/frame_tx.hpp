#pragma once
// Transmit path every node shares: stamp the alive counter, encode, send. The counter
// advances only for a frame that really went out, so a frame that could not be built
// (a value out of its DBC range, a NaN) leaves no gap for the receivers to reject.
#include <cstdint>

#include "core/codec_status.hpp"
#include "core/e2e.hpp"
#include "fleet_can/codecs.hpp"
#include "hal/can_port.hpp"

namespace fleet::nodes {

struct TxCounters {
    std::uint32_t encode_refused = 0;  ///< a value could not be encoded: frame not sent
    std::uint32_t tx_failed = 0;       ///< the port refused the frame
};

/// Sends msg as instance `instance` of its family; `sent` is the frame that went out.
template <class Msg>
bool send_frame(hal::CanPort& port, Msg& msg, std::uint8_t instance, core::AliveCounterTx& counter, TxCounters& tx,
                hal::CanFrame& sent) {
    msg.alive_counter = counter.peek();
    hal::CanFrame& frame = sent;
    if (can::encode(msg, instance, frame) != core::CodecStatus::Ok) {
        ++tx.encode_refused;
        return false;
    }
    if (port.send(frame) != hal::CanStatus::Ok) {
        ++tx.tx_failed;
        return false;
    }
    counter.advance();
    return true;
}

template <class Msg>
bool send_frame(hal::CanPort& port, Msg& msg, std::uint8_t instance, core::AliveCounterTx& counter, TxCounters& tx) {
    hal::CanFrame frame;
    return send_frame(port, msg, instance, counter, tx, frame);
}

}  // namespace fleet::nodes
