#include "bounded_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include <fmt/format.h>

#include "one_line.hpp"

namespace enmpc::sim {

bool read_bounded_file(const std::filesystem::path& path, const std::string& what,
                       std::size_t max_bytes, std::string& text, std::string& error) {
  const auto refuse = [&](const std::string& why) {
    error = one_line(fmt::format("{}: {}", path.string(), why));
    return false;
  };
  // O_NONBLOCK: open() of a FIFO does not wait for a writer; fstat() then tells what it is.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return refuse(fmt::format("cannot read the {}: {}", what, std::strerror(errno)));
  struct stat info {};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    ::close(fd);
    return refuse(S_ISDIR(info.st_mode)
                      ? fmt::format("is a folder, not a {}", what)
                      : fmt::format("is not a regular file (a device, FIFO or socket): a {} must "
                                    "be a TOML file",
                                    what));
  }
  if (static_cast<std::uintmax_t>(info.st_size) > max_bytes) {
    ::close(fd);
    return refuse(
        fmt::format("is {} bytes; a {} may have at most {} bytes", info.st_size, what, max_bytes));
  }
  // As big as fstat() says (plus one byte, to see a file that grew), never max_bytes up front.
  text.assign(static_cast<std::size_t>(info.st_size) + 1, '\0');
  std::size_t used = 0;
  while (used <= max_bytes) {
    if (used == text.size()) text.resize(std::min(max_bytes + 1, 2 * text.size()));
    const ssize_t n = ::read(fd, text.data() + used, text.size() - used);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      text.clear();
      return refuse(fmt::format("cannot read the {}: {}", what, std::strerror(e)));
    }
    if (n == 0) break;
    used += static_cast<std::size_t>(n);
  }
  ::close(fd);
  if (used > max_bytes) {  // grew since fstat()
    text.clear();
    return refuse(fmt::format("a {} may have at most {} bytes", what, max_bytes));
  }
  text.resize(used);
  return true;
}

}  // namespace enmpc::sim
