// Subcommand registry of the cvarl program. Each subcommand lives in its own
// file and registers itself with a static `Command` object:
//
//   static cvarl::app::Command kIdentify("identify", "Identify a CVA model",
//       [](CLI::App& sub) { auto opts = ...; sub.add_option(...);
//                           return [opts] { ...; return 0; }; });
//
// The setup function declares the flags on `sub` and returns the action that
// runs after parsing. Actions return an exit code; errors are thrown as
// cvarl::InputError (exit 2) or cvarl::RunError (exit 1) and printed by main.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace cvarl::app {

using Action = std::function<int()>;
using Setup = std::function<Action(CLI::App&)>;

struct CommandInfo {
  std::string name;
  std::string description;
  Setup setup;
};

std::vector<CommandInfo>& command_registry();

// --seed: decimal digits only, at most 2^64 - 1. CLI11 alone would wrap "-1"
// and clamp "99999999999999999999" into seeds that look valid.
inline CLI::Validator seed_validator() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const std::string max = "18446744073709551615";
        const bool digits =
            !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        if (!digits || text.size() > max.size() || (text.size() == max.size() && text > max)) {
          return "expected a whole number in [0, " + max + "], got " + text;
        }
        return "";
      },
      "SEED");
}

struct Command {
  Command(std::string name, std::string description, Setup setup) {
    command_registry().push_back({std::move(name), std::move(description), std::move(setup)});
  }
};

}  // namespace cvarl::app
