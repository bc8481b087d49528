#pragma once
// Settings given as text on top of a scenario (a flag of `enmpc run`, --set KEY=VALUE, a keyword
// of Python's enmpc.run): checked and applied to every run that has the key, with the messages
// of the command line.

#include <string>
#include <vector>

#include "scenario.hpp"
#include "settings.hpp"

namespace enmpc::sim {

// Every setting with `flag` (the owners that share it: --nu of ENMPC and LMPC), in table order.
std::vector<const NumberSetting*> numbers_with_flag(const std::string& flag);
std::vector<const ChoiceSetting*> choices_with_flag(const std::string& flag);

// The full keys `run` has (its own and its plug-ins'), and every key of any plug-in: the
// candidates of "did you mean" (suggest.hpp). The list keys reference.breakpoints and load.steps
// are among them.
std::vector<std::string> keys_of_run(const Scenario& run);
std::vector<std::string> every_key();

// Applies the text of `flag` to every run that has a setting with it; "" or one line (also when
// no run has one).
std::string apply_flag(std::vector<Scenario>& runs, const std::string& flag,
                       const std::string& text);

// Sets full key `key` ("duration", "controller.Q", "machine.Rs", ...) to the value of `text` in
// every run that has it; "" or one line naming `what` (the flag) and what is allowed.
std::string apply_setting_text(std::vector<Scenario>& runs, const std::string& key,
                               const std::string& text, const std::string& what);

}  // namespace enmpc::sim
