/* Reset and fault handlers of the bare-metal images: enable the FPU, copy .data, clear .bss,
 * run main() and leave QEMU through semihosting with its result. No C library start-up, no
 * heap, no constructors. */
#include <stdint.h>

#include "semihosting.h"

extern uint32_t _data_load[], _data_start[], _data_end[], _bss_start[], _bss_end[];
extern uint32_t _stack_top[];
int main(void);

static void start(void) __attribute__((noinline, used));
static void start(void) {
  uint32_t* from = _data_load;
  uint32_t* to = _data_start;
  while (to < _data_end) *to++ = *from++;
  for (to = _bss_start; to < _bss_end;) *to++ = 0;
  semihosting_exit(main() == 0);
}

/* Full access to CP10/CP11 (the FPU) before any floating-point instruction (ARMv7-M ARM). */
__attribute__((naked)) void Reset_Handler(void) {
  __asm volatile(
      "ldr r0, =0xE000ED88\n"
      "ldr r1, [r0]\n"
      "orr r1, r1, #(0xF << 20)\n"
      "str r1, [r0]\n"
      "dsb\n"
      "isb\n"
      "b start\n");
}

static void fault(void) {
  semihosting_write("FAIL: processor fault\n");
  semihosting_exit(0);
}

__attribute__((section(".isr_vector"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(uintptr_t)_stack_top,
    Reset_Handler,
    fault,
    fault,
    fault,
    fault,
    fault,
    0,
    0,
    0,
    0,
    fault,
    fault,
    0,
    fault,
    fault};
