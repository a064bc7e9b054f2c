#include "sweep_plan.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <set>
#include <sstream>

#include "cvarl/core/error.h"
#include "cvarl/core/printable.h"
#include "cvarl/experiment/config.h"

namespace cvarl::app::sweep {

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(s);
  while (std::getline(in, part, sep)) parts.push_back(part);
  if (!s.empty() && s.back() == sep) parts.emplace_back();
  return parts;
}

std::uint64_t seed_number(const std::string& text, const std::string& whole) {
  std::uint64_t v = 0;
  const char* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || p != end || text[0] == '+' || text[0] == '-') {
    throw InputError(fmt::format("--seeds {}: expected seeds like 1-16 or 1,3,5-8 (whole numbers)",
                                 printable(whole)));
  }
  return v;
}

// A TOML value as toml++ writes it: the text after "v = " of a one-key table.
std::string toml_text(const toml::node& value) {
  toml::table t;
  value.visit([&](const auto& v) { t.insert("v", v); });
  std::ostringstream ss;
  ss << toml::toml_formatter(t, toml::toml_formatter::default_flags &
                                    ~toml::format_flags::indentation &
                                    ~toml::format_flags::allow_literal_strings);
  std::string s = ss.str();
  return s.substr(s.find('=') + 2);
}

// "table.key": bare TOML keys joined by dots.
std::vector<std::string> key_path(const std::string& key, const std::string& flag) {
  const auto parts = split(key, '.');
  for (const auto& p : parts) {
    const bool bare = !p.empty() && std::all_of(p.begin(), p.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    });
    if (!bare) {
      throw InputError(
          fmt::format("{}: expected a key like learn.lambda, got '{}'", flag, printable(key)));
    }
  }
  return parts;
}

// Splits "key=value" of a --set or --grid.
std::pair<std::string, std::string> key_and_value(const std::string& arg, const std::string& flag) {
  const size_t eq = arg.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError(fmt::format("{}: expected table.key=value, got '{}'", flag, printable(arg)));
  }
  if (arg.find_first_of("\r\n") != std::string::npos) {
    throw InputError(fmt::format("{}: a value on one line is expected", flag));
  }
  std::string key = arg.substr(0, eq);
  key_path(key, flag);
  return {key, arg.substr(eq + 1)};
}

// Parses "v = <text>" and returns its one value (an array for a grid).
toml::table parse_value(const std::string& text, const std::string& flag, const char* what) {
  toml::table t;
  try {
    t = toml::parse("v = " + text);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}: {} is not a TOML value ({}; strings need quotes)", flag, what,
                                 printable(std::string(e.description()))));
  }
  if (t.size() != 1 || !t.contains("v")) {
    throw InputError(fmt::format("{}: {} is not one TOML value", flag, what));
  }
  return t;
}

bool is_index(const std::string& part) {
  return !part.empty() && part.size() < 6 &&
         std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// Sets `key` (a dotted path) of `root` to `value`, creating missing tables.
// A number after an array of tables picks its element, counted from 0:
// world.robots.1.top_speed is the second [[world.robots]]'s top_speed.
void apply(toml::table& root, const Setting& s) {
  const auto path = key_path(s.key, s.flag);
  auto prefix = [&](size_t end) {
    return fmt::format("{}", fmt::join(path.begin(), path.begin() + static_cast<long>(end), "."));
  };
  toml::table* t = &root;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    toml::node* n = t->get(path[i]);
    if (n == nullptr) {
      t = t->insert(path[i], toml::table{}).first->second.as_table();
    } else if (n->is_table()) {
      t = n->as_table();
    } else if (n->is_array() && i + 2 < path.size() && is_index(path[i + 1])) {
      toml::array& a = *n->as_array();
      const size_t k = std::stoul(path[i + 1]);
      if (k >= a.size() || !a[k].is_table()) {
        throw InputError(fmt::format("{}: {} has no table {} in the config ({} entries)", s.flag,
                                     prefix(i + 1), k, a.size()));
      }
      t = a[k].as_table();
      ++i;
    } else {
      throw InputError(
          fmt::format("{}: {} is not a table in the config (set it whole)", s.flag, prefix(i + 1)));
    }
  }
  const toml::table value = toml::parse("v = " + s.value);
  value.get("v")->visit([&](const auto& v) { t->insert_or_assign(path.back(), v); });
}

// Checks a config by the experiment's own reader; messages name `source`.
// Nodes set by a flag carry no line (toml++ does not copy source regions),
// and the reader of the top-level tables writes that line as ":0".
void check(const toml::table& root, const std::string& source) {
  try {
    experiment::experiment_config_from_toml(root, source);
  } catch (const InputError& e) {
    std::string msg = e.what();
    const std::string zero = source + ":0:";
    if (msg.rfind(zero, 0) == 0) msg = source + ":" + msg.substr(zero.size());
    throw InputError(msg);
  }
}

std::string config_text(const toml::table& root, const std::string& what) {
  std::ostringstream ss;
  ss << "# cvarl sweep task config: " << what << "\n" << root << "\n";
  return ss.str();
}

// A folder name from a point's label: letters, digits and ._=,+- kept,
// quotes and blanks dropped, anything else '_'.
std::string folder_name(const std::vector<Setting>& values) {
  std::string name;
  for (const Setting& s : values) {
    if (!name.empty()) name += ',';
    name += s.key + "=";
    for (char c : s.value) {
      if (c == '"' || c == '\'' || c == ' ') continue;
      const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' ||
                        c == '=' || c == ',' || c == '+' || c == '-';
      name += keep ? c : '_';
    }
  }
  return name;
}

}  // namespace

std::vector<std::uint64_t> parse_seeds(const std::string& text) {
  std::vector<std::uint64_t> seeds;
  std::set<std::uint64_t> seen;
  for (const std::string& part : split(text, ',')) {
    const size_t dash = part.find('-', 1);
    std::uint64_t lo = seed_number(part.substr(0, dash), text);
    std::uint64_t hi = dash == std::string::npos ? lo : seed_number(part.substr(dash + 1), text);
    if (hi < lo) throw InputError(fmt::format("--seeds {}: {} is empty", printable(text), part));
    if (hi - lo >= 100000) {
      throw InputError(fmt::format("--seeds {}: more than 100000 seeds", printable(text)));
    }
    for (std::uint64_t s = lo;; ++s) {
      if (!seen.insert(s).second) {
        throw InputError(fmt::format("--seeds {}: seed {} is given twice", printable(text), s));
      }
      seeds.push_back(s);
      if (s == hi) break;
    }
  }
  if (seeds.empty()) throw InputError("--seeds: no seeds given");
  return seeds;
}

Setting parse_set(const std::string& arg) {
  const std::string flag = "--set " + printable(arg);
  const auto [key, text] = key_and_value(arg, flag);
  const toml::table t = parse_value(text, flag, "the value");
  return {key, toml_text(*t.get("v")), flag};
}

GridAxis parse_grid(const std::string& arg) {
  const std::string flag = "--grid " + printable(arg);
  const auto [key, text] = key_and_value(arg, flag);
  const toml::table t = parse_value("[" + text + "]", flag, "the list of values");
  GridAxis axis{key, {}};
  std::set<std::string> seen;
  for (const toml::node& v : *t.get("v")->as_array()) {
    Setting s{key, toml_text(v), ""};
    s.flag = "--grid " + key + "=" + s.value;
    if (!seen.insert(s.value).second) {
      throw InputError(fmt::format("{}: the value {} is given twice", flag, s.value));
    }
    axis.values.push_back(std::move(s));
  }
  if (axis.values.empty()) throw InputError(flag + ": no values");
  return axis;
}

Plan make_plan(const Request& request) {
  Plan plan;
  plan.config = request.config;
  plan.seeds = parse_seeds(request.seeds);
  plan.run_flags = request.run_flags;
  std::set<std::string> keys;
  for (const std::string& a : request.sets) {
    plan.sets.push_back(parse_set(a));
    if (!keys.insert(plan.sets.back().key).second) {
      throw InputError(plan.sets.back().flag + ": the key is set twice");
    }
  }
  for (const std::string& a : request.grids) {
    plan.grid.push_back(parse_grid(a));
    if (!keys.insert(plan.grid.back().key).second) {
      throw InputError(fmt::format("--grid {}: the key is also given by another --set or --grid",
                                   plan.grid.back().key));
    }
  }

  // The config as given (its own errors name its lines), then each --set in
  // turn, then every grid point.
  toml::table root = experiment::load_experiment_config(request.config).raw;
  std::string what = request.config;
  for (const Setting& s : plan.sets) {
    apply(root, s);
    check(root, s.flag);
    what += " " + s.flag;
  }
  size_t count = 1;
  for (const GridAxis& a : plan.grid) {
    count *= a.values.size();
    if (count > 10000) throw InputError("--grid: more than 10000 grid points");
  }
  std::set<std::string> names;
  for (size_t i = 0; i < count; ++i) {
    Point p;
    size_t rest = i;
    std::vector<size_t> index(plan.grid.size());
    for (size_t a = plan.grid.size(); a-- > 0;) {
      index[a] = rest % plan.grid[a].values.size();
      rest /= plan.grid[a].values.size();
    }
    toml::table point_root = root;
    std::string flags;
    for (size_t a = 0; a < plan.grid.size(); ++a) {
      const Setting& s = plan.grid[a].values[index[a]];
      apply(point_root, s);
      p.values.push_back(s);
      flags += (flags.empty() ? "" : " ") + s.flag;
      p.label += (p.label.empty() ? "" : ", ") + s.key + "=" + s.value;
    }
    if (!plan.grid.empty()) {
      check(point_root, flags);
      p.name = folder_name(p.values);
      if (p.name.size() > 200) p.name = fmt::format("point{}", i);
      if (!names.insert(p.name).second) {
        throw InputError(fmt::format("--grid: two points share the folder name {}", p.name));
      }
    }
    p.config_text = config_text(point_root, flags.empty() ? what : what + " " + flags);
    plan.points.push_back(std::move(p));
  }
  for (size_t i = 0; i < plan.points.size(); ++i) {
    for (std::uint64_t seed : plan.seeds) {
      const std::string leaf = fmt::format("seed{}", seed);
      plan.tasks.push_back(
          {i, seed, plan.points[i].name.empty() ? leaf : plan.points[i].name + "/" + leaf});
    }
  }
  return plan;
}

}  // namespace cvarl::app::sweep
