// SPDX-License-Identifier: Apache-2.0
/*
 * startup.c - reset handler and vector table of the STM32F405 (RM0090
 * 12.2, Table 61: 16 system exceptions and 82 interrupts).
 *
 * Reset: the FPU is enabled first (CPACR CP10/CP11 full access: the C code
 * is compiled for the hard-float ABI and may touch the FPU anywhere), then
 * .data is copied from flash, .bss zeroed, and main() called.  Lazy FPU
 * stacking is left at its reset default (FPCCR.ASPEN = LSPEN = 1): an
 * interrupt reserves room for the FP registers but saves them only if the
 * handler uses the FPU, as the control tick does.
 */
#include <stdint.h>

#include "stm32f405_regs.h"

/* Linker-script symbols (stm32f405.ld): addresses only, declared as arrays. */
extern uint32_t _sidata[], _sdata[], _edata[], _sbss[], _ebss[], _estack[];
int main(void);
void Reset_Handler(void);
void Default_Handler(void);

void Reset_Handler(void)
{
    STM32_CPACR |= STM32_CPACR_CP10_CP11_FULL;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    /* The linker symbols are addresses of distinct objects: compare them as
     * integers. */
    const uint32_t *src = _sidata;
    uint32_t *dst = _sdata;
    const uintptr_t data_words = ((uintptr_t)_edata - (uintptr_t)_sdata) / 4u;
    for (uintptr_t i = 0u; i < data_words; i++) {
        dst[i] = src[i];
    }
    uint32_t *bss = _sbss;
    const uintptr_t bss_words = ((uintptr_t)_ebss - (uintptr_t)_sbss) / 4u;
    for (uintptr_t i = 0u; i < bss_words; i++) {
        bss[i] = 0u;
    }
    (void)main();
    for (;;) {
        __asm__ volatile("wfi");
    }
}

void Default_Handler(void)
{
    for (;;) {
        __asm__ volatile("bkpt #0");
    }
}

#define WEAK_ALIAS __attribute__((weak, alias("Default_Handler")))
void NMI_Handler(void) WEAK_ALIAS;
void HardFault_Handler(void) WEAK_ALIAS;
void MemManage_Handler(void) WEAK_ALIAS;
void BusFault_Handler(void) WEAK_ALIAS;
void UsageFault_Handler(void) WEAK_ALIAS;
void SVC_Handler(void) WEAK_ALIAS;
void DebugMon_Handler(void) WEAK_ALIAS;
void PendSV_Handler(void) WEAK_ALIAS;
void SysTick_Handler(void) WEAK_ALIAS;
void CAN1_RX0_IRQHandler(void) WEAK_ALIAS;
void CAN1_SCE_IRQHandler(void) WEAK_ALIAS;
void TIM4_IRQHandler(void) WEAK_ALIAS;
void USART1_IRQHandler(void) WEAK_ALIAS;

typedef void (*vector_t)(void);

__attribute__((section(".isr_vector"),
               used)) static const vector_t vectors[16 + STM32_IRQ_COUNT] = {
    (vector_t)(uintptr_t)_estack,
    Reset_Handler,
    NMI_Handler,
    HardFault_Handler,
    MemManage_Handler,
    BusFault_Handler,
    UsageFault_Handler,
    0,
    0,
    0,
    0,
    SVC_Handler,
    DebugMon_Handler,
    0,
    PendSV_Handler,
    SysTick_Handler,
    Default_Handler,     /* IRQ 0 */
    Default_Handler,     /* IRQ 1 */
    Default_Handler,     /* IRQ 2 */
    Default_Handler,     /* IRQ 3 */
    Default_Handler,     /* IRQ 4 */
    Default_Handler,     /* IRQ 5 */
    Default_Handler,     /* IRQ 6 */
    Default_Handler,     /* IRQ 7 */
    Default_Handler,     /* IRQ 8 */
    Default_Handler,     /* IRQ 9 */
    Default_Handler,     /* IRQ 10 */
    Default_Handler,     /* IRQ 11 */
    Default_Handler,     /* IRQ 12 */
    Default_Handler,     /* IRQ 13 */
    Default_Handler,     /* IRQ 14 */
    Default_Handler,     /* IRQ 15 */
    Default_Handler,     /* IRQ 16 */
    Default_Handler,     /* IRQ 17 */
    Default_Handler,     /* IRQ 18 */
    Default_Handler,     /* IRQ 19 */
    CAN1_RX0_IRQHandler, /* IRQ 20 */
    Default_Handler,     /* IRQ 21 */
    CAN1_SCE_IRQHandler, /* IRQ 22 */
    Default_Handler,     /* IRQ 23 */
    Default_Handler,     /* IRQ 24 */
    Default_Handler,     /* IRQ 25 */
    Default_Handler,     /* IRQ 26 */
    Default_Handler,     /* IRQ 27 */
    Default_Handler,     /* IRQ 28 */
    Default_Handler,     /* IRQ 29 */
    TIM4_IRQHandler,     /* IRQ 30 */
    Default_Handler,     /* IRQ 31 */
    Default_Handler,     /* IRQ 32 */
    Default_Handler,     /* IRQ 33 */
    Default_Handler,     /* IRQ 34 */
    Default_Handler,     /* IRQ 35 */
    Default_Handler,     /* IRQ 36 */
    USART1_IRQHandler,   /* IRQ 37 */
    Default_Handler,     /* IRQ 38 */
    Default_Handler,     /* IRQ 39 */
    Default_Handler,     /* IRQ 40 */
    Default_Handler,     /* IRQ 41 */
    Default_Handler,     /* IRQ 42 */
    Default_Handler,     /* IRQ 43 */
    Default_Handler,     /* IRQ 44 */
    Default_Handler,     /* IRQ 45 */
    Default_Handler,     /* IRQ 46 */
    Default_Handler,     /* IRQ 47 */
    Default_Handler,     /* IRQ 48 */
    Default_Handler,     /* IRQ 49 */
    Default_Handler,     /* IRQ 50 */
    Default_Handler,     /* IRQ 51 */
    Default_Handler,     /* IRQ 52 */
    Default_Handler,     /* IRQ 53 */
    Default_Handler,     /* IRQ 54 */
    Default_Handler,     /* IRQ 55 */
    Default_Handler,     /* IRQ 56 */
    Default_Handler,     /* IRQ 57 */
    Default_Handler,     /* IRQ 58 */
    Default_Handler,     /* IRQ 59 */
    Default_Handler,     /* IRQ 60 */
    Default_Handler,     /* IRQ 61 */
    Default_Handler,     /* IRQ 62 */
    Default_Handler,     /* IRQ 63 */
    Default_Handler,     /* IRQ 64 */
    Default_Handler,     /* IRQ 65 */
    Default_Handler,     /* IRQ 66 */
    Default_Handler,     /* IRQ 67 */
    Default_Handler,     /* IRQ 68 */
    Default_Handler,     /* IRQ 69 */
    Default_Handler,     /* IRQ 70 */
    Default_Handler,     /* IRQ 71 */
    Default_Handler,     /* IRQ 72 */
    Default_Handler,     /* IRQ 73 */
    Default_Handler,     /* IRQ 74 */
    Default_Handler,     /* IRQ 75 */
    Default_Handler,     /* IRQ 76 */
    Default_Handler,     /* IRQ 77 */
    Default_Handler,     /* IRQ 78 */
    Default_Handler,     /* IRQ 79 */
    Default_Handler,     /* IRQ 80 */
    Default_Handler,     /* IRQ 81 */
};
