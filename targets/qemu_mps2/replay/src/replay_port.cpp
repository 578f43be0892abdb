#include "replay/replay_port.hpp"

namespace fleet::replay {

hal::CanStatus ReplayCanPort::send(const hal::CanFrame& frame) {
    if (!hal::frame_is_valid(frame)) {
        ++counters_.tx_invalid;
        return hal::CanStatus::Invalid;
    }
    if (pending_ == kTxCapacity) {
        ++counters_.tx_dropped_full;
        return hal::CanStatus::TxFull;
    }
    tx_[pending_] = frame;
    tx_step_[pending_] = step_;
    ++pending_;
    ++counters_.tx_frames;
    return hal::CanStatus::Ok;
}

bool ReplayCanPort::accepts(const hal::CanFrame& f) const {
    if (filter_count_ == 0) return true;
    for (std::size_t k = 0; k < filter_count_; ++k) {
        if (hal::filter_accepts(filters_[k], f)) return true;
    }
    return false;
}

hal::CanStatus ReplayCanPort::receive(hal::CanFrame& out) {
    Record r;
    for (;;) {
        const ReadStatus st = input_.next(r);
        if (st == ReadStatus::End) return hal::CanStatus::Empty;
        if (st == ReadStatus::Error) {
            ++counters_.io_errors;
            return hal::CanStatus::IoError;
        }
        if (!accepts(r.frame)) {
            ++port_counters_.filtered;
            continue;
        }
        out = r.frame;
        ++counters_.rx_frames;
        return hal::CanStatus::Ok;
    }
}

hal::CanStatus ReplayCanPort::receive_until(hal::CanFrame& out, hal::TimeNs) {
    const hal::CanStatus st = receive(out);
    return st == hal::CanStatus::Empty ? hal::CanStatus::Timeout : st;
}

hal::CanStatus ReplayCanPort::set_filters(const hal::CanFilter* filters, std::size_t count) {
    if (count > kMaxFilters) return hal::CanStatus::TooMany;
    for (std::size_t k = 0; k < count; ++k) {
        if (!hal::filter_is_valid(filters[k])) return hal::CanStatus::Invalid;
    }
    for (std::size_t k = 0; k < count; ++k) filters_[k] = filters[k];
    filter_count_ = count;
    return hal::CanStatus::Ok;
}

bool ReplayCanPort::flush_to(ReplayWriter& out) {
    bool ok = true;
    for (std::size_t k = 0; k < pending_; ++k) {
        if (!out.output_frame(tx_step_[k], tx_[k])) {
            ++port_counters_.write_errors;
            ok = false;
        }
    }
    pending_ = 0;
    return ok;
}

}  // namespace fleet::replay
