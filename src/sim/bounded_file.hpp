#pragma once
// Reading a user's input file: only a regular file of bounded size, never a device that never
// ends (/dev/zero), a FIFO that blocks or a folder.

#include <cstddef>
#include <filesystem>
#include <string>

namespace enmpc::sim {

// Reads all of `path` into `text` if it is a regular file of at most `max_bytes`. Otherwise
// false and one line in `error` naming the path and what `what` (e.g. "sweep spec") must be.
bool read_bounded_file(const std::filesystem::path& path, const std::string& what,
                       std::size_t max_bytes, std::string& text, std::string& error);

}  // namespace enmpc::sim
