/* Start-up for QEMU mps2-an500: vector table, .data/.bss set-up, FPU enable, stack painting,
   static constructors, main, then a semihosting exit carrying main's return value. */
#include <stdint.h>

extern uint32_t __data_load, __data_start, __data_end, __bss_start, __bss_end;
extern uint32_t __stack_limit, __stack_top;
extern void (*__preinit_array_start[])(void);
extern void (*__preinit_array_end[])(void);
extern void (*__init_array_start[])(void);
extern void (*__init_array_end[])(void);

int main(void);
void dss_semihosting_exit(int code);

#define DSS_STACK_PAINT 0xA5A5A5A5u

void Reset_Handler(void);
void Default_Handler(void);

void Default_Handler(void) {
  /* An unexpected fault or interrupt: leave QEMU with a distinctive code instead of hanging. */
  dss_semihosting_exit(0x7F);
  for (;;) {
  }
}

void NMI_Handler(void) __attribute__((weak, alias("Default_Handler")));
void HardFault_Handler(void) __attribute__((weak, alias("Default_Handler")));
void MemManage_Handler(void) __attribute__((weak, alias("Default_Handler")));
void BusFault_Handler(void) __attribute__((weak, alias("Default_Handler")));
void UsageFault_Handler(void) __attribute__((weak, alias("Default_Handler")));
void SVC_Handler(void) __attribute__((weak, alias("Default_Handler")));
void PendSV_Handler(void) __attribute__((weak, alias("Default_Handler")));
void SysTick_Handler(void) __attribute__((weak, alias("Default_Handler")));

/* Entries as addresses: word 0 is the initial stack pointer, the rest are handlers. */
__attribute__((section(".vectors"), used)) const uintptr_t dss_vector_table[16] = {
    (uintptr_t)&__stack_top,
    (uintptr_t)Reset_Handler,
    (uintptr_t)NMI_Handler,
    (uintptr_t)HardFault_Handler,
    (uintptr_t)MemManage_Handler,
    (uintptr_t)BusFault_Handler,
    (uintptr_t)UsageFault_Handler,
    0u,
    0u,
    0u,
    0u,
    (uintptr_t)SVC_Handler,
    0u,
    0u,
    (uintptr_t)PendSV_Handler,
    (uintptr_t)SysTick_Handler,
};

__attribute__((noreturn)) void Reset_Handler(void) {
  /* Full access to CP10/CP11 (the FPU) before any floating-point instruction runs. */
  volatile uint32_t* const cpacr = (volatile uint32_t*)0xE000ED88u;
  *cpacr |= (0xFu << 20);
  __asm volatile("dsb\n isb" ::: "memory");

  for (uint32_t *src = &__data_load, *dst = &__data_start; dst < &__data_end;) *dst++ = *src++;
  for (uint32_t* dst = &__bss_start; dst < &__bss_end;) *dst++ = 0u;

  /* Paint the stack below the current frame for the high-water mark. */
  uint32_t* sp;
  __asm volatile("mov %0, sp" : "=r"(sp));
  for (uint32_t* p = &__stack_limit; p < sp - 16; ++p) *p = DSS_STACK_PAINT;

  for (void (**f)(void) = __preinit_array_start; f < __preinit_array_end; ++f) (*f)();
  for (void (**f)(void) = __init_array_start; f < __init_array_end; ++f) (*f)();

  dss_semihosting_exit(main());
  for (;;) {
  }
}

/* Bytes of stack never touched since reset. */
uint32_t dss_stack_unused_bytes(void) {
  const uint32_t* p = &__stack_limit;
  while (p < &__stack_top && *p == DSS_STACK_PAINT) ++p;
  return (uint32_t)((const char*)p - (const char*)&__stack_limit);
}

uint32_t dss_stack_size_bytes(void) {
  return (uint32_t)((const char*)&__stack_top - (const char*)&__stack_limit);
}

/* The stack guard: the lowest DSS_STACK_GUARD_WORDS words of the stack keep their paint. A stack
   that has reached them is about to overwrite .bss; the superloop checks this every iteration.
   256 bytes: larger than any single frame of the firmware path (the deepest is the solver's). */
#define DSS_STACK_GUARD_WORDS 64u
int dss_stack_guard_intact(void) {
  const uintptr_t base = (uintptr_t)&__stack_limit;
  for (uint32_t i = 0; i < DSS_STACK_GUARD_WORDS; ++i)
    if (*(const volatile uint32_t*)(base + 4u * i) != DSS_STACK_PAINT) return 0;
  return 1;
}

/* Test image only: what an overflowing stack does to the guard band. */
void dss_stack_guard_smash(void) {
  volatile uint32_t* guard = (volatile uint32_t*)((uintptr_t)&__stack_limit + 4u * (DSS_STACK_GUARD_WORDS / 2u));
  *guard = 0u;
}
