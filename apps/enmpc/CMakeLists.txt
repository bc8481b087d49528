add_executable(enmpc main.cpp run_options.cpp run_command.cpp plots.cpp)
target_link_libraries(enmpc PRIVATE enmpc::sim CLI11::CLI11 fmt::fmt)
