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
// default_world_spec(), and so does every key a [world] table leaves out.
WorldSpec world_spec_from_toml(const toml::table& root, const std::string& source);

// Reads and parses a config file: InputError "file:line: ..." for a syntax
// error or invalid UTF-8, "file: the config is empty ..." for a document
// without a single key (an empty or truncated file is not taken for the
// defaults). Every config reader of the program should start here.
toml::table parse_config_file(const std::filesystem::path& path);

// parse_config_file + world_spec_from_toml.
WorldSpec load_world_spec(const std::filesystem::path& path);

// configs/paper.toml's world: the struct defaults with its two robots, the
// passer and the shooter (tests/world/default_world_test.cc checks that the
// two agree field by field). A config without a [world] table gives this.
WorldSpec default_world_spec();

// Throws InputError ("<source>: world.<key>: <reason>") for a spec that
// cannot run: non-positive sizes, lengths and speeds above 1e6, substeps
// above 10000, step_limit above 1e7, images above 16384 px a side, hfov
// outside (0, pi), no passer or no shooter, start regions outside the
// field, robot names with separators or control characters, ...
void validate_world_spec(const WorldSpec& spec, const std::string& source);

}  // namespace cvarl::world
