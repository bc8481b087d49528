#pragma once
// Which build of enmpc wrote a result: the project version and the GNU build id of the linked
// program that holds this code (a hash the linker computes over it), so a sweep store made by
// one build is never resumed by another (docs/SWEEPS.md).

#include <string>

namespace enmpc::sim {

// "enmpc 0.1.0 (build 3f2a...)". Without a build-id note the build is the FNV-1a hash of the
// program file itself.
const std::string& program_version();

}  // namespace enmpc::sim
