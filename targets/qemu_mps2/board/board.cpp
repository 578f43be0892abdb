// mps2-an386 board support for the replay images: the device IRQ vectors (none is used:
// every line goes to Default_Handler), timer 0 started before main(), and faults that end
// QEMU with a distinct exit status instead of spinning until the runner's timeout.
#include <cstddef>
#include <utility>

#include "cortex_m/registers.hpp"
#include "cortex_m/vectors.hpp"
#include "qemu_mps2/icount_clock.hpp"
#include "qemu_mps2/memory_map.hpp"
#include "qemu_mps2/semihosting.hpp"

namespace {
constexpr std::uint32_t kExitFault = 6;

[[noreturn]] void fault_exit(const char* what) {
    qemu_mps2::semihost::write0(what);
    qemu_mps2::semihost::exit(kExitFault);
}

template <std::size_t... I>
constexpr auto irq_table(std::index_sequence<I...>) {
    struct Table {
        cortex_m::VectorEntry e[sizeof...(I)];
    };
    return Table{{((void)I, cortex_m::VectorEntry(Default_Handler))...}};
}
}  // namespace

extern "C" {
void board_early_init() { qemu_mps2::start_free_running(qemu_mps2::timer0()); }

void HardFault_Handler() { fault_exit("fleet qemu image: HardFault\n"); }
void MemManage_Handler() { fault_exit("fleet qemu image: MemManage fault\n"); }
void BusFault_Handler() { fault_exit("fleet qemu image: BusFault\n"); }
void UsageFault_Handler() { fault_exit("fleet qemu image: UsageFault\n"); }
}

extern "C" const auto qemu_mps2_irq_vectors __attribute__((section(".isr_vector.irq"), used)) =
    irq_table(std::make_index_sequence<qemu_mps2::kDeviceIrqs>{});
