# enmpc-reproduce, the study tool of the reproduction (README.md here): the same simulation
# library as enmpc, and enmpc's scenario runner and plots (apps/enmpc, enmpc_cli_support).
# Not installed: it is run from the repository root, where it finds scenarios/ and its template.
add_executable(enmpc-reproduce main.cpp reproduce_command.cpp reproduction.cpp)
target_link_libraries(enmpc-reproduce PRIVATE enmpc::sim enmpc_cli_support CLI11::CLI11 fmt::fmt)
