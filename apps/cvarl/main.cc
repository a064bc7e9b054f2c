// cvarl: the command-line program. Subcommands register themselves (see
// command.h); this file parses, dispatches and maps errors to exit codes:
// 0 success, 1 a run that failed, 2 bad usage or bad input.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <map>

#include "command.h"
#include "cvarl/core/error.h"
#include "cvarl/core/progress.h"

namespace cvarl::app {
std::vector<CommandInfo>& command_registry() {
  static std::vector<CommandInfo> registry;
  return registry;
}
}  // namespace cvarl::app

int main(int argc, char** argv) {
  using namespace cvarl::app;
  CLI::App app{
      "cvarl: robots that learn cooperative soccer from their cameras, by CVA local\n"
      "predictive models and modular Q-learning (simulation, then a MuJoCo 'real' world).\n"
      "Example: cvarl run --config configs/paper.toml --seed 1 --out runs/paper"};
  app.set_version_flag("--version", std::string("cvarl ") + CVARL_VERSION);
  bool quiet = false;
  app.add_flag("-q,--quiet", quiet, "No progress output on stderr");
  app.require_subcommand(1);

  auto& registry = command_registry();
  std::sort(registry.begin(), registry.end(),
            [](const CommandInfo& a, const CommandInfo& b) { return a.name < b.name; });
  std::map<CLI::App*, Action> actions;
  for (auto& info : registry) {
    CLI::App* sub = app.add_subcommand(info.name, info.description);
    actions[sub] = info.setup(*sub);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "cvarl: error: %s (see cvarl --help)\n", e.what());
    return 2;
  }
  cvarl::Progress::set_quiet(quiet);

  try {
    for (auto& [sub, action] : actions) {
      if (sub->parsed()) return action();
    }
    return 2;
  } catch (const cvarl::InputError& e) {
    std::fprintf(stderr, "cvarl: error: %s\n", e.what());
    return 2;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "cvarl: error: %s\n", e.what());
    return 2;
  } catch (const cvarl::RunError& e) {
    std::fprintf(stderr, "cvarl: run failed: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cvarl: internal error: %s\n", e.what());
    return 1;
  }
}
