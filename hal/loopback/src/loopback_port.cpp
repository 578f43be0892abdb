#include "hal/loopback/loopback_port.hpp"

#include "hal/loopback/loopback_bus.hpp"

namespace hal::loopback {

LoopbackPort::LoopbackPort(LoopbackBus& bus) : rx_(bus.config().rx_fifo_capacity) {
    if (bus.attach(*this, slot_)) bus_ = &bus;
}

LoopbackPort::~LoopbackPort() {
    if (bus_ != nullptr) bus_->detach(slot_);
}

CanStatus LoopbackPort::send(const CanFrame& frame) {
    if (!frame_is_valid(frame)) {
        ++counters_.tx_invalid;
        return CanStatus::Invalid;
    }
    if (bus_ == nullptr) {
        ++counters_.io_errors;
        return CanStatus::IoError;
    }
    const CanStatus status = bus_->enqueue(slot_, frame);
    if (status == CanStatus::Ok) {
        ++counters_.tx_frames;
    } else {
        ++counters_.tx_dropped_full;
    }
    return status;
}

CanStatus LoopbackPort::receive(CanFrame& out) {
    if (bus_ == nullptr) {
        ++counters_.io_errors;
        return CanStatus::IoError;
    }
    bus_->process();
    return pop(out);
}

CanStatus LoopbackPort::receive_until(CanFrame& out, TimeNs /*deadline_ns*/) {
    const CanStatus status = receive(out);
    return status == CanStatus::Empty ? CanStatus::Timeout : status;
}

CanStatus LoopbackPort::set_filters(const CanFilter* filters, std::size_t count) {
    if (count > kMaxFilters) return CanStatus::TooMany;
    if (count > 0 && filters == nullptr) return CanStatus::Invalid;
    for (std::size_t i = 0; i < count; ++i) {
        if (!filter_is_valid(filters[i])) return CanStatus::Invalid;
    }
    for (std::size_t i = 0; i < count; ++i) filters_[i] = filters[i];
    filter_count_ = count;
    return CanStatus::Ok;
}

bool LoopbackPort::accepts(const CanFrame& frame) const {
    if (filter_count_ == 0) return true;
    for (std::size_t i = 0; i < filter_count_; ++i) {
        if (filter_accepts(filters_[i], frame)) return true;
    }
    return false;
}

void LoopbackPort::deliver(const CanFrame& frame, TimeNs delivered_ns) {
    if (!accepts(frame)) return;
    if (rx_count_ >= rx_.size()) {
        ++counters_.rx_overruns;  // newest frame lost, as in a full hardware FIFO
        return;
    }
    RxEntry& e = rx_[(rx_head_ + rx_count_) % rx_.size()];
    e.frame = frame;
    e.delivered_ns = delivered_ns;
    ++rx_count_;
}

CanStatus LoopbackPort::pop(CanFrame& out) {
    if (rx_count_ == 0) return CanStatus::Empty;
    const RxEntry& e = rx_[rx_head_];
    out = e.frame;
    last_rx_delivery_ns_ = e.delivered_ns;
    rx_head_ = (rx_head_ + 1) % rx_.size();
    --rx_count_;
    ++counters_.rx_frames;
    return CanStatus::Ok;
}

}  // namespace hal::loopback
