// enmpc-reproduce: the study tool that reproduces the paper's experiments (README.md here).
// Built from the same simulation library as enmpc, and from enmpc's scenario runner and plots.

#include <exception>
#include <new>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "reproduce_command.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "enmpc-reproduce: run every paper scenario (scenarios/fig*.toml) and the measurements "
      "behind each difference from the paper; write the page and its figures into "
      "OUT/page/ (--study studies/reproduction: also over the committed study). Run from the "
      "repository root."};
  enmpc::study::ReproduceOptions options;
  enmpc::study::add_reproduce_options(app, options);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    enmpc::study::print_error(fmt::format("{} (see enmpc-reproduce --help)", e.what()));
    return 2;
  }
  // Whatever escapes (an allocation that fails, a page value missing) still ends in one line.
  try {
    return enmpc::study::reproduce_command(options);
  } catch (const std::bad_alloc&) {
    enmpc::study::print_error("out of memory");
    return 1;
  } catch (const std::exception& e) {
    enmpc::study::print_error(e.what());
    return 1;
  }
}
