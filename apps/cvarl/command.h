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

struct Command {
  Command(std::string name, std::string description, Setup setup) {
    command_registry().push_back({std::move(name), std::move(description), std::move(setup)});
  }
};

}  // namespace cvarl::app
