#include "qemu_mps2/calibration.hpp"

#include "cortex_m/dwt.hpp"
#include "cortex_m/systick.hpp"
#include "qemu_mps2/icount_clock.hpp"

namespace qemu_mps2 {

namespace {
constexpr std::uint32_t kN1 = 1000;
constexpr std::uint32_t kN2 = 1'001'000;  // 2 000 000 instructions more: 50 000 ticks of 40 ns

// Exactly two instructions per iteration (SUBS, BNE); n >= 1.
__attribute__((noinline)) void spin(std::uint32_t n) {
    __asm volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
}

// Ticks of `read` (an up-counting view of a counter `mask` wide) over spin(n).
template <class Read>
std::uint32_t ticks_over(std::uint32_t n, Read read, std::uint32_t mask = 0xFFFFFFFFu) {
    const std::uint32_t a = read();
    spin(n);
    return (read() - a) & mask;
}
}  // namespace

Calibration calibrate() {
    Calibration c;
    c.loop_instructions = 2u * (kN2 - kN1);
    CmsdkTimerRegs& t = timer0();
    const auto timer = [&t] { return elapsed_ticks(t); };
    c.timer_ticks = ticks_over(kN2, timer) - ticks_over(kN1, timer);
    const std::uint32_t a = elapsed_ticks(t);
    c.back_to_back_ticks = elapsed_ticks(t) - a;

    // SysTick counts down from its reload: elapsed = start - now (24 bits, no wrap over 50 000 ticks).
    constexpr std::uint32_t kMask = cortex_m::systick::kMaxReload;
    cortex_m::systick::start(kMask + 1u, false);
    spin(100);  // past the first reload (CVR reads 0 right after the write)
    const auto systick = [] { return kMask - cortex_m::systick::current(); };
    c.systick_ticks = (ticks_over(kN2, systick, kMask) - ticks_over(kN1, systick, kMask)) & kMask;
    cortex_m::systick::stop();

    c.dwt_cyccnt_present = cortex_m::dwt::enable_cycle_counter();
    if (c.dwt_cyccnt_present) {
        const auto cyc = [] { return cortex_m::dwt::cycle_count(); };
        c.dwt_cycles = ticks_over(kN2, cyc) - ticks_over(kN1, cyc);
    }
    return c;
}

void format_calibration(const Calibration& c, fleet::core::TextBuffer& out) {
    const auto line = [&out](const char* key, std::uint32_t v) { out.add(key).add("=").add(v).add("\n"); };
    line("cal_loop_instructions", c.loop_instructions);
    line("cal_timer_ticks", c.timer_ticks);
    line("cal_timer_ns_per_tick", kNsPerSysclk);
    line("cal_systick_ticks", c.systick_ticks);
    line("cal_back_to_back_ticks", c.back_to_back_ticks);
    line("cal_dwt_cyccnt_present", c.dwt_cyccnt_present ? 1u : 0u);
    line("cal_dwt_cycles", c.dwt_cycles);
}

}  // namespace qemu_mps2
