#pragma once
// Translation of hal::CanFilter to the kernel's CAN_RAW_FILTER entries.
#include <linux/can.h>

#include "hal/can_frame.hpp"

namespace hal::lnx {

/// hal::CanFilter has no format bit, so the format is inferred: a filter whose
/// id or mask uses bits above 0x7FF matches extended frames only, otherwise
/// standard frames only (CAN_EFF_FLAG is added to the mask so the two never
/// alias); remote frames are excluded (CAN_RTR_FLAG in the mask). mask 0 gives
/// {0, 0}: every frame. Bits above 29 are dropped; callers reject them first.
/// The loopback port applies the same rule. Pure, O(1).
can_filter to_kernel_filter(const hal::CanFilter& filter);

}  // namespace hal::lnx
