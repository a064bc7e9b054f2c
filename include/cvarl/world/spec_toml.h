// Reading a WorldSpec from the [world] tables of a TOML config
// (configs/paper.toml is the documented default; docs/world.md lists the
// keys). Other top-level tables ([real], [sysid], [learn], ...) belong to
// other modules and are ignored here; inside [world] every key must be
// known and every value valid, else InputError naming the source, line and
// key, e.g. "configs/x.toml:12: unknown key world.ball.radus".
#pragma once

#include <toml++/toml.h>

#include <filesystem>
#include <string>

#include "cvarl/world/spec.h"

namespace cvarl::world {

// `source` names the file in error messages. A missing [world] table gives
// the defaults of spec.h plus the two default robots (passer, shooter).
WorldSpec world_spec_from_toml(const toml::table& root, const std::string& source);

// Parses the file (syntax errors -> InputError "file:line: ...").
WorldSpec load_world_spec(const std::filesystem::path& path);

// The spec used when no config is given: the paper's two robots.
WorldSpec default_world_spec();

// Throws InputError ("<source>: world.<key>: <reason>") for a spec that
// cannot run: non-positive sizes, hfov outside (0, pi), no passer or no
// shooter, start regions outside the field, ...
void validate_world_spec(const WorldSpec& spec, const std::string& source);

}  // namespace cvarl::world
