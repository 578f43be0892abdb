#pragma once
// The step and reject fields UAV_Status and MON_Status share (docs/design.md §5): last and
// worst step time, overruns and receive rejects, each saturated at its field's top.
#include <cstdint>

#include "core/codec_status.hpp"
#include "core/step_stats.hpp"
#include "hal/time.hpp"

namespace fleet::nodes {

template <class Status>
void fill_step_status(Status& s, const core::StepStats& steps, const core::RejectCounters& rejects) {
    s.step_time_us = static_cast<std::uint16_t>(core::saturate(steps.last_ns() / hal::kNsPerUs, Status::kStepTimeMax));
    s.step_time_max_us =
        static_cast<std::uint16_t>(core::saturate(steps.max_ns() / hal::kNsPerUs, Status::kStepTimeMaxMax));
    s.overruns = static_cast<std::uint8_t>(core::saturate(steps.overruns(), Status::kOverrunsMax));
    s.rx_rejected = static_cast<std::uint8_t>(core::saturate(rejects.total(), Status::kRxRejectedMax));
}

}  // namespace fleet::nodes
