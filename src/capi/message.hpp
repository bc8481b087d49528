#pragma once
// The one-line messages of the C interfaces: "field: what is wrong", truncated to the buffer.

#include <cstddef>

namespace enmpc::capi {

inline void copy_message(char* out, std::size_t size, const char* field, const char* what) {
  std::size_t n = 0;
  for (const char* p = field; *p != '\0' && n + 1 < size; ++p) out[n++] = *p;
  for (const char* p = ": "; *p != '\0' && n + 1 < size; ++p) out[n++] = *p;
  for (const char* p = what; *p != '\0' && n + 1 < size; ++p) out[n++] = *p;
  out[n] = '\0';
}

}  // namespace enmpc::capi
