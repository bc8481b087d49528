#pragma once
// The command line of the recorded-state table generators (make_state_table.cpp,
// make_fcs_mpc_state_table.cpp): the table to stdout, or --check FILE: fail if the committed
// file differs from `text` or the host's C interface decides otherwise than the core.

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace enmpc::embedded {

// `check_c_interface()`: the states the C interface decides otherwise (-1: it failed to start).
inline int state_table_main(int argc, char** argv, const std::string& text,
                            int (*check_c_interface)(), const char* program) {
  if (argc == 3 && std::string(argv[1]) == "--check") {
    std::ifstream in(argv[2], std::ios::binary);
    std::stringstream committed;
    committed << in.rdbuf();
    if (committed.str() != text) {
      std::fprintf(stderr,
                   "%s is not what the controller decides on the recorded states; regenerate it "
                   "with `bash tools/embedded.sh --regenerate`\n",
                   argv[2]);
      return 1;
    }
    const int differing = check_c_interface();
    if (differing != 0) {
      std::fprintf(stderr, "the C interface decides differently from the core on %d states\n",
                   differing);
      return 1;
    }
    std::printf("%s is current; the C interface decides as the core on every state\n", argv[2]);
    return 0;
  }
  if (argc != 1) {
    std::fprintf(stderr, "usage: %s [--check FILE]\n", program);
    return 2;
  }
  std::fputs(text.c_str(), stdout);
  return 0;
}

}  // namespace enmpc::embedded
