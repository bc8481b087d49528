#pragma once
// A failed check in a fuzz target names its line and aborts, so libFuzzer keeps the input.

#include <cstdio>
#include <cstdlib>

#define require(condition) fuzz_check(condition, #condition, __FILE__, __LINE__)

inline void fuzz_check(bool condition, const char* what, const char* file, int line) {
  if (condition) return;
  std::fprintf(stderr, "%s:%d: check failed: %s\n", file, line, what);
  std::abort();
}
