// cvarl: the command-line program. Subcommands register themselves (see
// command.h); this file parses, dispatches and maps errors to exit codes:
// 0 success, 1 a run that failed, 2 bad usage or bad input.
#include <malloc.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <map>
#include <string>

#include "command.h"
#include "cvarl/core/error.h"
#include "cvarl/core/progress.h"

namespace cvarl::app {
std::vector<CommandInfo>& command_registry() {
  static std::vector<CommandInfo> registry;
  return registry;
}
}  // namespace cvarl::app

namespace {

// The message on one line whatever it quotes: the modules quote the file's
// text through core/printable.h, but a flag's value (quoted by CLI11) or a
// path may hold a newline too. Control bytes become \xNN; other bytes (a
// UTF-8 path) are kept as they are.
std::string one_line(const char* msg) {
  std::string out;
  for (const char* p = msg; *p != '\0'; ++p) {
    const auto c = static_cast<unsigned char>(*p);
    if (c < 0x20 || c == 0x7f) {
      char buf[5];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += *p;
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace cvarl::app;
  // Keep freed memory for reuse instead of handing blocks above 128 KB back
  // to the kernel: identification allocates and frees blocks of a few
  // hundred KB per candidate, and touching fresh pages again costs a page
  // fault each (about 2200 of them, 45 % of `cvarl identify`'s CPU on a
  // 3000-row record; docs/sysid.md, "Speed"). Blocks above 32 MB are still
  // mapped on their own, and at most 64 MB of free memory is kept.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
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
    std::fprintf(stderr, "cvarl: error: %s (see cvarl --help)\n", one_line(e.what()).c_str());
    return 2;
  }
  cvarl::Progress::set_quiet(quiet);

  try {
    for (auto& [sub, action] : actions) {
      if (sub->parsed()) return action();
    }
    return 2;
  } catch (const cvarl::InputError& e) {
    std::fprintf(stderr, "cvarl: error: %s\n", one_line(e.what()).c_str());
    return 2;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "cvarl: error: %s\n", one_line(e.what()).c_str());
    return 2;
  } catch (const cvarl::RunError& e) {
    std::fprintf(stderr, "cvarl: run failed: %s\n", one_line(e.what()).c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cvarl: internal error: %s\n", one_line(e.what()).c_str());
    return 1;
  }
}
