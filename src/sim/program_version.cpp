#include "program_version.hpp"

#include <dlfcn.h>
#include <elf.h>
#include <fcntl.h>
#include <link.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include <fmt/format.h>

#include "file_digest.hpp"

#ifndef ENMPC_VERSION
#define ENMPC_VERSION ""
#endif

namespace enmpc::sim {
namespace {

struct Search {
  std::uintptr_t address;  // of code in the object we look for
  std::string build_id;    // hex, or "" if it has no note
};

std::size_t aligned(std::size_t n, std::size_t alignment) {
  return (n + alignment - 1) / alignment * alignment;
}

// The NT_GNU_BUILD_ID note of the loaded object that holds `address`.
int visit(dl_phdr_info* info, std::size_t, void* data) {
  auto* search = static_cast<Search*>(data);
  bool holds = false;
  for (int i = 0; i < info->dlpi_phnum; ++i) {
    const ElfW(Phdr)& segment = info->dlpi_phdr[i];
    const std::uintptr_t start = info->dlpi_addr + segment.p_vaddr;
    if (segment.p_type == PT_LOAD && search->address >= start &&
        search->address < start + segment.p_memsz)
      holds = true;
  }
  if (!holds) return 0;
  for (int i = 0; i < info->dlpi_phnum; ++i) {
    const ElfW(Phdr)& segment = info->dlpi_phdr[i];
    if (segment.p_type != PT_NOTE) continue;
    const std::size_t alignment = segment.p_align == 8 ? 8 : 4;
    const auto* at = reinterpret_cast<const unsigned char*>(info->dlpi_addr + segment.p_vaddr);
    const unsigned char* end = at + segment.p_memsz;
    while (at + sizeof(ElfW(Nhdr)) <= end) {
      ElfW(Nhdr) note;
      std::memcpy(&note, at, sizeof note);
      const unsigned char* name = at + sizeof note;
      const unsigned char* desc = name + aligned(note.n_namesz, alignment);
      if (desc + note.n_descsz > end) break;
      if (note.n_type == NT_GNU_BUILD_ID && note.n_namesz == 4 &&
          std::memcmp(name, "GNU", 4) == 0) {
        for (std::size_t k = 0; k < note.n_descsz; ++k)
          search->build_id += fmt::format("{:02x}", desc[k]);
        return 1;
      }
      at = desc + aligned(note.n_descsz, alignment);
    }
  }
  return 1;
}

// FNV-1a of the file that holds this code, for programs linked without a build id.
std::string file_hash() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&file_hash), &info) == 0 || !info.dli_fname)
    return "unknown";
  const char* path = info.dli_fname[0] ? info.dli_fname : "/proc/self/exe";
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return "unknown";
  std::vector<char> block(1 << 20);
  Fnv1a64 hash;
  for (ssize_t n; (n = ::read(fd, block.data(), block.size())) > 0;)
    hash.add(block.data(), static_cast<std::size_t>(n));
  ::close(fd);
  return fmt::format("{:016x}", hash.value());
}

}  // namespace

const std::string& program_version() {
  static const std::string version = [] {
    Search search{reinterpret_cast<std::uintptr_t>(&visit), {}};
    ::dl_iterate_phdr(visit, &search);
    const std::string build = search.build_id.empty() ? file_hash() : search.build_id;
    const std::string number = ENMPC_VERSION;
    return fmt::format("enmpc{}{} (build {})", number.empty() ? "" : " ", number, build);
  }();
  return version;
}

}  // namespace enmpc::sim
