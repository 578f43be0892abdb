#pragma once
// QEMU mps2-an386 (Arm AN386: the AN385 FPGA image with a Cortex-M4F), as QEMU 7.2 models it
// (hw/arm/mps2.c, the AN385/AN386 branch). Only what the replay images use.
#include <cstdint>

namespace qemu_mps2 {

constexpr std::uintptr_t kSsram1Base = 0x00000000u;  ///< ZBT SSRAM1, 4 MB: code (-kernel loads the ELF here)
constexpr std::uint32_t kSsram1Bytes = 4u << 20;
constexpr std::uintptr_t kSsram23Base = 0x20000000u;  ///< ZBT SSRAM2&3, 4 MB: data, bss, stack
constexpr std::uint32_t kSsram23Bytes = 4u << 20;
constexpr std::uintptr_t kPsramBase = 0x21000000u;  ///< PSRAM, 16 MB (unused)

constexpr std::uintptr_t kTimer0Base = 0x40000000u;  ///< CMSDK APB timer 0 (IRQ 8)
constexpr std::uintptr_t kTimer1Base = 0x40001000u;  ///< CMSDK APB timer 1 (IRQ 9)
constexpr std::uintptr_t kDualTimerBase = 0x40002000u;
constexpr std::uintptr_t kUart0Base = 0x40004000u;

/// SYSCLK = PCLK of the APB timers and SysTick's processor clock (SYSCLK_FRQ in mps2.c).
constexpr std::uint32_t kSysclkHz = 25'000'000u;
constexpr std::uint32_t kNsPerSysclk = 1'000'000'000u / kSysclkHz;  ///< 40
static_assert(kNsPerSysclk * kSysclkHz == 1'000'000'000u, "whole nanoseconds per tick");

constexpr std::uint8_t kDeviceIrqs = 32;  ///< NVIC lines on AN385/AN386

}  // namespace qemu_mps2
