/* SPDX-License-Identifier: Apache-2.0 */
/*
 * stm32f405.ld - memory layout of the STM32F405RG/VG/ZG (RM0090 2.3):
 * 1 MiB flash at 0x08000000; 128 KiB SRAM (SRAM1 112 KiB + SRAM2 16 KiB,
 * contiguous) at 0x20000000; 64 KiB CCM data RAM at 0x10000000 (no DMA).
 *
 * Flash (sectors: RM0090 3.3, Table 5):
 *   sector 0      0x08000000  16 KiB  the vector table, nothing else (the
 *                                     core fetches it from 0x08000000)
 *   sectors 1, 2  0x08004000  32 KiB  PARAMS: the parameter store's A/B
 *                                     pages (fja_board_params.h); no section
 *                                     is placed there, so .elf and .hex
 *                                     hold nothing in it and the .bin
 *                                     (objcopy --gap-fill 0xFF) reads erased
 *   sectors 3-11  0x0800C000  976 KiB code, read-only data, .data's image
 *
 * Everything the firmware keeps lives in SRAM1: .data, .bss and the main
 * stack (FJA_STACK_SIZE below the top of the used area, not the top of RAM,
 * so the image's RAM figure includes it).  CCM is left free.  No heap.
 */
ENTRY(Reset_Handler)

/* The main stack, sized from its static bound (cost_report.py, checked by
 * build.arm_stack): the thread's deepest path, the boot's parameter load
 * (1744 B; the tick is not started yet, and a parameter save masks it),
 * with both CAN interrupts nested on it (368 B), is 2112 B.  The reserve
 * is that and a margin of 400 B (19 %), for a compiler or a change that
 * deepens a frame before the check is run.  The tick's path with both
 * CAN interrupts nested on it (860 B), on the idle loop's frames, stays
 * well below that. */
FJA_STACK_SIZE = 2512;

MEMORY
{
    VECTORS (rx) : ORIGIN = 0x08000000, LENGTH = 16K
    PARAMS  (r)  : ORIGIN = 0x08004000, LENGTH = 32K
    FLASH   (rx) : ORIGIN = 0x0800C000, LENGTH = 976K
    RAM    (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
    CCM     (rw) : ORIGIN = 0x10000000, LENGTH = 64K
}

/* The parameter sectors, for the board's flash part. */
_fja_params_start = ORIGIN(PARAMS);
_fja_params_end = ORIGIN(PARAMS) + LENGTH(PARAMS);

SECTIONS
{
    .isr_vector : { KEEP(*(.isr_vector)) } > VECTORS

    .text :
    {
        *(.text .text.*)
        *(.rodata .rodata.*)
        KEEP(*(.init)) KEEP(*(.fini))
        . = ALIGN(4);
    } > FLASH

    .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

    .init_array : { KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array)) } > FLASH
    .fini_array : { KEEP(*(SORT(.fini_array.*))) KEEP(*(.fini_array)) } > FLASH

    _sidata = LOADADDR(.data);
    .data : ALIGN(4)
    {
        _sdata = .;
        *(.data .data.*)
        . = ALIGN(4);
        _edata = .;
    } > RAM AT > FLASH

    .bss (NOLOAD) : ALIGN(4)
    {
        _sbss = .;
        *(.bss .bss.*) *(COMMON)
        . = ALIGN(4);
        _ebss = .;
    } > RAM

    .stack (NOLOAD) : ALIGN(8)
    {
        _sstack = .;
        . += FJA_STACK_SIZE;
        . = ALIGN(8);
        _estack = .;
    } > RAM

    /DISCARD/ : { *(.ARM.attributes.discard) }
}

ASSERT(ORIGIN(PARAMS) == 0x08004000 && LENGTH(PARAMS) == 0x8000,
       "the parameter store is flash sectors 1 and 2")
ASSERT(ORIGIN(FLASH) == 0x0800C000, "code starts at sector 3")
