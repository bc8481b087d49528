#pragma once
// The C interfaces' controllers live in the caller's buffer: placement-new at the first address
// in it aligned for T. No heap, no exceptions.

#include <cstddef>
#include <cstdint>
#include <new>

namespace enmpc::capi {

// Bytes a buffer needs for one T at any alignment of its start.
template <class T>
constexpr std::size_t placement_size() {
  return sizeof(T) + alignof(T) - 1;
}

// A fresh T built in `memory` (`size` >= placement_size<T>() bytes, checked by the caller).
template <class T>
T* place(void* memory) {
  const std::uintptr_t address = reinterpret_cast<std::uintptr_t>(memory);
  const std::uintptr_t alignment = alignof(T);
  void* aligned =
      static_cast<unsigned char*>(memory) + (alignment - address % alignment) % alignment;
  return ::new (aligned) T{};
}

}  // namespace enmpc::capi
