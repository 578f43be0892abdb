#pragma once
// Translation of hal::CanFilter to the kernel's CAN_RAW_FILTER entries.
#include <linux/can.h>

#include "hal/can_frame.hpp"

namespace hal::lnx {

/// The filter's format becomes CAN_EFF_FLAG in id and mask, so standard and
/// extended identifiers never alias; remote frames are excluded (CAN_RTR_FLAG in
/// the mask). mask 0 gives {0, 0}: every frame, as hal::filter_accepts. Bits above
/// the format's width are dropped; callers reject them first. Pure, O(1).
can_filter to_kernel_filter(const hal::CanFilter& filter);

}  // namespace hal::lnx
