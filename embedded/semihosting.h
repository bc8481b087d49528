/* The two semihosting calls the images need (Arm semihosting, SYS_WRITE0 and SYS_EXIT), and a
 * decimal printer: no C library I/O, no heap. */
#ifndef ENMPC_EMBEDDED_SEMIHOSTING_H
#define ENMPC_EMBEDDED_SEMIHOSTING_H

#include <stdint.h>

static inline uint32_t semihosting_call(uint32_t operation, const void* argument) {
  register uint32_t r0 __asm("r0") = operation;
  register const void* r1 __asm("r1") = argument;
  __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

static inline void semihosting_write(const char* text) {
  semihosting_call(0x04, text);
}

/* Ends the QEMU run: exit status 0 on success, 1 otherwise. */
static inline void semihosting_exit(int success) {
  semihosting_call(0x18, (const void*)(uintptr_t)(success ? 0x20026u : 0x20023u));
  for (;;) {
  }
}

static inline void semihosting_write_u64(uint64_t value) {
  char digits[24];
  int n = (int)sizeof digits - 1;
  digits[n] = '\0';
  do {
    digits[--n] = (char)('0' + (int)(value % 10u));
    value /= 10u;
  } while (value != 0 && n > 0);
  semihosting_write(digits + n);
}

#endif
