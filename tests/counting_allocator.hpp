#pragma once
// A counting allocator for one test binary: replaces every global operator new and delete, and
// (outside sanitizer builds, whose runtime owns malloc) malloc, calloc, realloc and free, and
// counts the allocations made while a CountAllocations is alive. Include in exactly one file of
// a test binary.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define ENMPC_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ENMPC_SANITIZED 1
#endif
#endif

namespace enmpc::test {

struct AllocationCounters {
  std::atomic<bool> counting{false};
  std::atomic<std::uint64_t> allocations{0};
  std::atomic<std::uint64_t> bytes{0};
};

inline AllocationCounters& allocation_counters() {
  static AllocationCounters counters;
  return counters;
}

inline void count_allocation(std::size_t size) {
  AllocationCounters& c = allocation_counters();
  if (c.counting.load(std::memory_order_relaxed)) {
    c.allocations.fetch_add(1, std::memory_order_relaxed);
    c.bytes.fetch_add(size, std::memory_order_relaxed);
  }
}

// Counts the allocations of this thread's (and any other's) code from construction on.
class CountAllocations {
 public:
  CountAllocations() {
    AllocationCounters& c = allocation_counters();
    c.allocations = 0;
    c.bytes = 0;
    c.counting = true;
  }
  ~CountAllocations() { allocation_counters().counting = false; }
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;
  std::uint64_t allocations() const { return allocation_counters().allocations; }
  std::uint64_t bytes() const { return allocation_counters().bytes; }
};

// Whether malloc itself is counted, not only operator new.
constexpr bool kCountsMalloc =
#ifdef ENMPC_SANITIZED
    false;
#else
    true;
#endif

}  // namespace enmpc::test

#ifndef ENMPC_SANITIZED
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t size) {
  enmpc::test::count_allocation(size);
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  enmpc::test::count_allocation(n * size);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  enmpc::test::count_allocation(size);
  return __libc_realloc(p, size);
}
void free(void* p) {
  __libc_free(p);
}
}
#endif

namespace enmpc::test::detail {

inline void* allocate(std::size_t size) {
#ifdef ENMPC_SANITIZED
  count_allocation(size);  // malloc is not replaced: count here
#endif
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

inline void* allocate_aligned(std::size_t size, std::align_val_t alignment) {
  count_allocation(size);  // aligned_alloc is not replaced: count here
  const auto a = static_cast<std::size_t>(alignment);
  const std::size_t rounded = (size + a - 1) / a * a;
  if (void* p = std::aligned_alloc(a, rounded == 0 ? a : rounded)) return p;
  throw std::bad_alloc();
}

}  // namespace enmpc::test::detail

// Every replaceable global allocation function ([new.delete]).
void* operator new(std::size_t size) {
  return enmpc::test::detail::allocate(size);
}
void* operator new[](std::size_t size) {
  return enmpc::test::detail::allocate(size);
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return enmpc::test::detail::allocate(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return enmpc::test::detail::allocate(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t size, std::align_val_t a) {
  return enmpc::test::detail::allocate_aligned(size, a);
}
void* operator new[](std::size_t size, std::align_val_t a) {
  return enmpc::test::detail::allocate_aligned(size, a);
}
void* operator new(std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return enmpc::test::detail::allocate_aligned(size, a);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return enmpc::test::detail::allocate_aligned(size, a);
  } catch (...) {
    return nullptr;
  }
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  std::free(p);
}
