/* Common SECTIONS for a Cortex-M image (ARMv7-M). INCLUDEd by a board's linker script, which
 * defines MEMORY { FLASH, RAM } and the symbol __stack_size (bytes, multiple of 8).
 *
 * FLASH: .isr_vector (core words, then the board's device IRQs), .text, .rodata, unwind
 *        tables, init arrays, then the load image of .data.
 * RAM:   .data, .bss, free, then the main stack (the top __stack_size bytes, ending at
 *        _estack, the top of RAM). No heap: nothing here gives malloc memory, and the ASSERTs below fail
 *        the link if malloc or _sbrk is linked in anyway.
 */
ENTRY(Reset_Handler)

SECTIONS
{
    .isr_vector ORIGIN(FLASH) :
    {
        __isr_vector_start = .;
        KEEP(*(.isr_vector))
        KEEP(*(.isr_vector.irq))
        __isr_vector_end = .;
    } > FLASH

    .text :
    {
        . = ALIGN(4);
        *(.text .text.* .gnu.linkonce.t.*)
        *(.glue_7) *(.glue_7t) *(.vfp11_veneer) *(.v4_bx)
        KEEP(*(.init))
        KEEP(*(.fini))
        . = ALIGN(4);
        _etext = .;
    } > FLASH

    .rodata :
    {
        . = ALIGN(4);
        *(.rodata .rodata.* .gnu.linkonce.r.*)
        . = ALIGN(4);
    } > FLASH

    .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
    .ARM.exidx :
    {
        __exidx_start = .;
        *(.ARM.exidx* .gnu.linkonce.armexidx.*)
        __exidx_end = .;
    } > FLASH

    .preinit_array :
    {
        . = ALIGN(4);
        __preinit_array_start = .;
        KEEP(*(.preinit_array*))
        __preinit_array_end = .;
    } > FLASH

    .init_array :
    {
        . = ALIGN(4);
        __init_array_start = .;
        KEEP(*(SORT(.init_array.*)))
        KEEP(*(.init_array*))
        __init_array_end = .;
    } > FLASH

    /* Destructors of static objects never run (main does not return). */
    .fini_array :
    {
        . = ALIGN(4);
        __fini_array_start = .;
        KEEP(*(SORT(.fini_array.*)))
        KEEP(*(.fini_array*))
        __fini_array_end = .;
    } > FLASH

    .data :
    {
        . = ALIGN(4);
        _sdata = .;
        *(.data .data.* .gnu.linkonce.d.*)
        . = ALIGN(4);
        _edata = .;
    } > RAM AT> FLASH
    _sidata = LOADADDR(.data);

    .bss (NOLOAD) :
    {
        . = ALIGN(4);
        _sbss = .;
        __bss_start__ = _sbss;
        *(.bss .bss.* .gnu.linkonce.b.*)
        *(COMMON)
        . = ALIGN(4);
        _ebss = .;
        __bss_end__ = _ebss;
    } > RAM

    /* Stack budget: reserves __stack_size bytes after .bss so that .data + .bss + stack must
     * fit RAM. It is counted in the RAM use --print-memory-usage shows (and in "bss" of
     * arm-none-eabi-size), and an overflow fails the link with "region RAM overflowed". */
    .stack_reserve (NOLOAD) :
    {
        . = ALIGN(8);
        . = . + __stack_size;
    } > RAM

    /* The main stack itself is the top __stack_size bytes of RAM and grows down from _estack,
     * so an overflow runs into free RAM before it reaches .bss. */
    __stack_bottom = ORIGIN(RAM) + LENGTH(RAM) - __stack_size;
    __stack_top = ORIGIN(RAM) + LENGTH(RAM);
    _estack = __stack_top;

    /* Bytes between the end of .bss and the bottom of the stack (neither heap nor stack). */
    __ram_free = __stack_bottom - _ebss;

    /DISCARD/ : { *(.note.GNU-stack) *(.gnu_debuglink) }

    .ARM.attributes 0 : { *(.ARM.attributes) }
}

ASSERT(__stack_size % 8 == 0, "__stack_size must be a multiple of 8 (AAPCS stack alignment)")
ASSERT(__stack_size >= 256, "__stack_size below 256 bytes: an exception frame with FPU state alone takes 104")
ASSERT(_ebss <= __stack_bottom, "RAM overflow: .data + .bss reach into the stack region")
ASSERT(_estack % 8 == 0, "_estack must be 8-byte aligned")
/* No heap (docs/design.md §7). A board that really wants one must not include this file. */
ASSERT(!DEFINED(malloc) && !DEFINED(_malloc_r), "malloc is linked into a heap-free image (see the map file)")
ASSERT(!DEFINED(_sbrk) && !DEFINED(_sbrk_r), "_sbrk is linked into a heap-free image (see the map file)")
ASSERT(!DEFINED(free) && !DEFINED(_free_r), "free is linked into a heap-free image (see the map file)")
ASSERT(!DEFINED(_Znwj) && !DEFINED(_Znaj), "operator new is linked into a heap-free image (see the map file)")
ASSERT(!DEFINED(_ZdlPv) && !DEFINED(_ZdlPvj) && !DEFINED(_ZdaPv), "operator delete is linked into a heap-free image (see the map file)")
