// Every input the program reads, spoiled every way a user's file can be
// spoiled: empty, truncated, wrong types, NaN and inf,
// unknown keys, negative and huge sizes, missing columns, invalid UTF-8, a
// directory where a file belongs, a path that does not exist, bad flags.
// Each must exit 2 within the time limit with exactly one line on stderr,
// `cvarl: error: ...`, naming the file and the line or key, and leave no
// output behind (the --out / --save target does not exist afterwards).
//
// What the CLI reads: TOML configs (run, simulate, bench), CSV (identify,
// predict), model JSON (predict), a run directory (report) and flags. It
// loads no agent or Q-table file and no MJCF (the MuJoCo model is generated
// from the config); their readers are fuzzed instead (fuzz/).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_run.h"

namespace {

namespace fs = std::filesystem;
using cvarl::testing::slurp;

// Generous for a sanitizer build; a correct rejection takes well under 1 s.
constexpr int kTimeoutSeconds = 60;

// A bad input and what the one error line must mention.
struct Case {
  std::string what;   // for the failure message
  std::string args;   // after `cvarl -q`
  std::string names;  // a substring the error line must contain (file, key, flag)
};

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("cvarl_bad_input_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "a_directory");
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  fs::path path(const std::string& name) const { return dir_ / name; }

  // Runs `cvarl -q <args>` and checks the contract; `out` is the output
  // path the command was given, which must not exist afterwards.
  void expect_rejected(const Case& c, const fs::path& out) {
    SCOPED_TRACE(c.what + ": cvarl " + c.args);
    fs::remove_all(out);
    const fs::path so = dir_ / "stdout.txt", se = dir_ / "stderr.txt";
    const std::string cmd = "timeout -k 5 " + std::to_string(kTimeoutSeconds) + " " +
                            std::string(CVARL_BINARY) + " -q " + c.args + " > " + so.string() +
                            " 2> " + se.string();
    const int status = std::system(cmd.c_str());
    const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    const std::string err = slurp(se);
    EXPECT_NE(rc, 124) << "timed out after " << kTimeoutSeconds << " s";
    EXPECT_EQ(rc, 2) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_TRUE(!err.empty() && err.back() == '\n') << err;
    EXPECT_EQ(err.rfind("cvarl: error: ", 0), 0u) << err;
    EXPECT_NE(err.find(c.names), std::string::npos) << "'" << c.names << "' not in: " << err;
    EXPECT_FALSE(fs::exists(out)) << out << " was left behind";
    // No temporary of an atomic write either.
    if (fs::is_directory(out.parent_path())) {
      for (const auto& e : fs::directory_iterator(out.parent_path())) {
        EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
      }
    }
  }

  fs::path dir_;
};

// ---- TOML configs: `cvarl run` ---------------------------------------------

// configs/paper.toml cut to a few trials, so that a config wrongly accepted
// ends in seconds instead of running the paper's budget into the timeout.
toml::table tiny_config() {
  toml::table root = toml::parse_file(std::string(CVARL_SOURCE_DIR) + "/configs/paper.toml");
  root.insert_or_assign("sysid",
                        toml::table{{"estimate_trials", 6}, {"max_lag", 2}, {"max_order", 2}});
  root.insert_or_assign("schedule", toml::table{{"passer_trials", 4},
                                                {"shooter_trials", 4},
                                                {"curve_window", 2},
                                                {"relearn_trials", 0},
                                                {"restarts", 1},
                                                {"passer_again_trials", 0}});
  root.insert_or_assign(
      "evaluation",
      toml::table{{"sim_trials", 2}, {"real_before_trials", 1}, {"real_after_trials", 1}});
  root.insert_or_assign("baselines", toml::table{{"methods", toml::array{}}});
  root["world"].as_table()->insert_or_assign("step_limit", 300);
  return root;
}

std::string text_of(const toml::table& t) {
  std::ostringstream ss;
  ss << t << "\n";
  return ss.str();
}

// tiny_config() with table `section` (dotted, e.g. "world.ball") given `key`
// set to the raw TOML `value` (written as text so that nan and inf survive).
std::string tiny_with(const std::string& section, const std::string& key,
                      const std::string& value) {
  toml::table root = tiny_config();
  toml::table* t = &root;
  std::stringstream parts(section);
  for (std::string part; std::getline(parts, part, '.');) {
    if (!t->contains(part)) t->insert_or_assign(part, toml::table{});
    t = (*t)[part].as_table();
  }
  t->erase(key);
  // Re-parse the edited table with the raw value appended to its section.
  std::string text = text_of(root);
  const std::string header = "[" + section + "]\n";
  const std::size_t at = text.find(header);
  const std::string line = key + " = " + value + "\n";
  if (at == std::string::npos) return text + "\n" + header + line;
  return text.insert(at + header.size(), line);
}

TEST_F(BadInput, RunConfigs) {
  const fs::path out = path("run_out");
  const std::string tiny = text_of(tiny_config());
  auto run = [&](const std::string& what, const std::string& file, const std::string& text,
                 const std::string& names) {
    const fs::path cfg = write(file, text);
    expect_rejected(
        {what, "run --world sim --no-report --config " + cfg.string() + " --out " + out.string(),
         names.empty() ? cfg.string() : names},
        out);
  };
  run("empty file", "empty.toml", "", "");
  run("only comments", "comments.toml", "# nothing here\n\n", "");
  const std::size_t cut = tiny.find("hfov = ");
  ASSERT_NE(cut, std::string::npos);
  run("truncated in a number", "truncated.toml", tiny.substr(0, cut + 9) + "e", "truncated.toml:");
  run("truncated in a table header", "truncated2.toml", tiny + "[world.cam", "truncated2.toml:");
  run("wrong type", "type.toml", tiny_with("learn", "gamma", "\"high\""), "learn.gamma");
  run("wrong type in world", "type2.toml", tiny_with("world.ball", "radius", "[0.1]"),
      "world.ball.radius");
  run("a table where a value belongs", "type3.toml", tiny_with("sysid", "max_lag", "{ a = 1 }"),
      "sysid.max_lag");
  run("nan", "nan.toml", tiny_with("learn", "gamma", "nan"), "learn.gamma");
  run("nan in world", "nan2.toml", tiny_with("world.ball", "radius", "nan"), "world.ball.radius");
  run("nan in a range", "nan3.toml", tiny_with("world", "ball_start", "{ x = nan, y = 0.5 }"),
      "world.ball_start.x");
  run("nan in a colour", "nan4.toml", tiny_with("world.goal", "colour", "[nan, 0.5, 0.5]"),
      "world.goal.colour");
  run("nan in real", "nan5.toml", tiny_with("real", "motor_gain", "[nan, 1.0]"), "real.motor_gain");
  run("inf", "inf.toml", tiny_with("world.field", "length", "inf"), "world.field.length");
  run("-inf", "inf2.toml", tiny_with("world.camera", "tilt", "-inf"), "world.camera.tilt");
  run("unknown top-level table", "unknown.toml", tiny + "[learning]\ngamma = 0.9\n", "learning");
  run("unknown key", "unknown2.toml", tiny_with("world.ball", "radus", "0.1"), "world.ball.radus");
  run("unknown key in sysid", "unknown3.toml", tiny_with("sysid", "max_lags", "3"),
      "sysid.max_lags");
  run("negative trials", "neg.toml", tiny_with("evaluation", "sim_trials", "-3"),
      "evaluation.sim_trials");
  run("negative size", "neg2.toml", tiny_with("world.camera", "width", "-160"),
      "world.camera.width");
  run("zero substeps", "neg3.toml", tiny_with("world", "substeps", "0"), "world.substeps");
  run("huge substeps", "huge.toml", tiny_with("world", "substeps", "2000000000"), "world.substeps");
  run("huge step limit", "huge2.toml", tiny_with("world", "step_limit", "2000000000"),
      "world.step_limit");
  run("huge image", "huge3.toml", tiny_with("world.camera", "width", "100000000"),
      "world.camera.width");
  run("integer beyond 32 bits", "huge4.toml", tiny_with("schedule", "passer_trials", "99999999999"),
      "schedule.passer_trials");
  run("integer beyond 64 bits", "huge5.toml",
      tiny_with("schedule", "passer_trials", "99999999999999999999"), "huge5.toml:");
  run("huge field", "huge6.toml", tiny_with("world.field", "length", "1e300"),
      "world.field.length");
  run("invalid UTF-8 in a string", "utf8.toml", tiny_with("real", "gl", "\"e\xffgl\""),
      "utf8.toml:");
  run("invalid UTF-8 in a comment", "utf8b.toml", "# caf\xe9\n" + tiny, "utf8b.toml:");
  run("a newline inside a value that is echoed", "echo.toml",
      tiny_with("real", "gl", "\"egl\\nosmesa\""), "real.gl");
  run(
      "a robot name with a newline", "name.toml",
      [&] {
        toml::table t = tiny_config();
        (*t["world"]["robots"].as_array())[0].as_table()->insert_or_assign("name", "pas\nser");
        return text_of(t);
      }(),
      "world.robots[0].name");
  run(
      "no shooter", "robots.toml",
      [&] {
        toml::table t = tiny_config();
        t["world"]["robots"].as_array()->erase(t["world"]["robots"].as_array()->begin() + 1);
        return text_of(t);
      }(),
      "world.robots");
  expect_rejected(
      {"a directory as the config",
       "run --world sim --config " + path("a_directory").string() + " --out " + out.string(),
       "--config"},
      out);
  expect_rejected(
      {"a config that does not exist",
       "run --world sim --config " + path("nope.toml").string() + " --out " + out.string(),
       "nope.toml"},
      out);
}

TEST_F(BadInput, RunFlags) {
  const fs::path out = path("run_out");
  const fs::path cfg = write("tiny.toml", text_of(tiny_config()));
  const std::string base = "run --world sim --no-report --config " + cfg.string();
  for (const Case& c : std::vector<Case>{
           {"seed not a number", base + " --seed abc --out " + out.string(), "--seed"},
           {"negative seed", base + " --seed -1 --out " + out.string(), "--seed"},
           {"seed beyond 64 bits", base + " --seed 99999999999999999999 --out " + out.string(),
            "--seed"},
           {"unknown world", "run --world moon --config " + cfg.string() + " --out " + out.string(),
            "--world"},
           {"unknown flag", base + " --sed 3 --out " + out.string(), "--sed"},
           {"no --out", base, "--out"},
       }) {
    expect_rejected(c, out);
  }
  // An --out that is a file, not a directory: nothing may be written into it.
  const fs::path file = write("a_file", "keep me\n");
  const std::string before = slurp(file);
  {
    SCOPED_TRACE("--out is a file");
    const int status = std::system(("timeout -k 5 60 " + std::string(CVARL_BINARY) + " -q " + base +
                                    " --out " + file.string() + " 2> " + path("err").string())
                                       .c_str());
    EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2);
    const std::string err = slurp(path("err"));
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_NE(err.find(file.string()), std::string::npos) << err;
    EXPECT_EQ(slurp(file), before);
  }
}

// ---- CSV data: `cvarl identify` --------------------------------------------

std::string good_rows(int n) {
  std::string rows;
  for (int i = 0; i < n; ++i) {
    rows += std::to_string(i % 7) + "," + std::to_string((i * 13) % 11) + "\n";
  }
  return rows;
}

TEST_F(BadInput, IdentifyCsv) {
  const fs::path model = path("model.json");
  const std::string io = " --inputs u --outputs y --max-lag 2 --save " + model.string();
  auto csv = [&](const std::string& what, const std::string& file, const std::string& text,
                 const std::string& names) {
    const fs::path f = write(file, text);
    expect_rejected({what, "identify --data " + f.string() + io, names}, model);
  };
  const std::string rows = good_rows(100);
  csv("empty file", "empty.csv", "", "empty.csv");
  csv("header only", "header.csv", "u,y\n", "header.csv");
  csv("truncated in a row", "trunc.csv", "u,y\n" + rows + "3,", "trunc.csv:102");
  csv("truncated header", "trunc2.csv", "u", "trunc2.csv");
  csv("text in a number", "text.csv", "u,y\n" + rows + "1,abc\n", "text.csv:102");
  csv("nan", "nan.csv", "u,y\n" + rows + "1,nan\n", "nan.csv:102");
  csv("NaN spelled otherwise", "nan2.csv", "u,y\n" + rows + "-NaN,1\n", "nan2.csv:102");
  csv("inf", "inf.csv", "u,y\n" + rows + "inf,1\n", "inf.csv:102");
  csv("beyond a double", "huge.csv", "u,y\n" + rows + "1e999,1\n", "huge.csv:102");
  csv("ragged", "ragged.csv", "u,y\n" + rows + "1,2,3\n", "ragged.csv:102");
  csv("missing output column", "cols.csv", "u,z\n" + rows, "'y'");
  csv("duplicate column", "dup.csv", "u,y,y\n1,2,3\n", "dup.csv:1");
  csv("invalid UTF-8 in the header", "utf8.csv", "u,y\xff\n" + rows, "utf8.csv:1");
  csv("invalid UTF-8 in a value", "utf8b.csv", "u,y\n" + rows + "1,\xc3\x28\n", "utf8b.csv:102");
  csv("a NUL byte", "nul.csv", "u,y\n" + rows + std::string("1,2\0", 4) + "\n", "nul.csv:102");
  csv("a blank line inside", "blank.csv", "u,y\n1,2\n\n" + rows, "blank.csv:3");
  csv("too few rows for the lag", "short.csv", "u,y\n1,2\n2,3\n3,1\n", "short.csv");
  std::string constant;
  for (int i = 0; i < 100; ++i) constant += std::to_string(i % 7) + ",4.5\n";
  csv("constant output", "const.csv", "u,y\n" + constant, "'y'");
  expect_rejected({"a directory as the data",
                   "identify --data " + path("a_directory").string() + io, "a_directory"},
                  model);
  expect_rejected(
      {"data that do not exist", "identify --data " + path("nope.csv").string() + io, "nope.csv"},
      model);
}

TEST_F(BadInput, IdentifyFlags) {
  const fs::path model = path("model.json");
  const fs::path data = write("ok.csv", "u,y\n" + good_rows(100));
  const std::string base = "identify --data " + data.string() + " --inputs u --outputs y";
  const std::string save = " --save " + model.string();
  for (const Case& c : std::vector<Case>{
           {"negative max lag", base + " --max-lag -1" + save, "--max-lag"},
           {"zero max lag", base + " --max-lag 0" + save, "--max-lag"},
           {"huge max lag", base + " --max-lag 100000" + save, "--max-lag"},
           {"max lag not a number", base + " --max-lag two" + save, "--max-lag"},
           {"min lag above max lag", base + " --min-lag 3 --max-lag 2" + save, "--min-lag"},
           {"negative max order", base + " --max-lag 2 --max-order -5" + save, "--max-order"},
           {"huge max order", base + " --max-lag 2 --max-order 99999" + save, "--max-order"},
           {"nan ridge", base + " --max-lag 2 --ridge nan" + save, "--ridge"},
           {"inf ridge", base + " --max-lag 2 --ridge inf" + save, "--ridge"},
           {"negative ridge", base + " --max-lag 2 --ridge -1" + save, "--ridge"},
           {"missing episode column", base + " --max-lag 2 --episode-column episode" + save,
            "'episode'"},
           {"episode column that is a channel", base + " --max-lag 2 --episode-column y" + save,
            "'y'"},
           {"a column named twice",
            "identify --data " + data.string() + " --inputs u --outputs u --max-lag 2" + save,
            "'u'"},
           {"no --outputs", "identify --data " + data.string() + " --inputs u" + save, "--outputs"},
       }) {
    expect_rejected(c, model);
  }
  // --save into a folder that does not exist, or onto a directory.
  const fs::path nested = path("no_such_dir") / "m.json";
  expect_rejected({"--save into a missing folder", base + " --max-lag 2 --save " + nested.string(),
                   nested.string()},
                  nested);
  const fs::path as_dir = path("a_directory");
  {
    SCOPED_TRACE("--save onto a directory");
    const int status = std::system(("timeout -k 5 60 " + std::string(CVARL_BINARY) + " -q " + base +
                                    " --max-lag 2 --save " + as_dir.string() + " > /dev/null 2> " +
                                    path("err").string())
                                       .c_str());
    EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2);
    const std::string err = slurp(path("err"));
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_NE(err.find("a_directory"), std::string::npos) << err;
    EXPECT_TRUE(fs::is_empty(as_dir));
  }
}

// ---- model JSON: `cvarl predict` -------------------------------------------

// A valid model file of l = 1, n = 1, m = 1, q = 1 with `edit` applied to
// its text: {"KEY": value} entries replace or add keys.
std::string model_text(const std::string& replace_key = "", const std::string& raw_value = "") {
  std::vector<std::pair<std::string, std::string>> keys = {{"l", "1"},
                                                           {"n", "1"},
                                                           {"A", "[[0.5]]"},
                                                           {"B", "[[1.0]]"},
                                                           {"C", "[[1.0]]"},
                                                           {"D", "[[0.0]]"},
                                                           {"K", "[[0.2]]"},
                                                           {"u_mean", "[0.0]"},
                                                           {"y_mean", "[0.0]"},
                                                           {"R", "[[0.1]]"},
                                                           {"state_map", "[[0.1, 0.2]]"},
                                                           {"input_names", "[\"u\"]"},
                                                           {"output_names", "[\"y\"]"}};
  bool replaced = false;
  for (auto& [k, v] : keys) {
    if (k == replace_key) v = raw_value, replaced = true;
  }
  if (!replace_key.empty() && !replaced) keys.emplace_back(replace_key, raw_value);
  std::string s = "{";
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (keys[i].second.empty()) continue;  // an empty value removes the key
    s += (s.size() > 1 ? ", \"" : "\"") + keys[i].first + "\": " + keys[i].second;
  }
  return s + "}\n";
}

TEST_F(BadInput, PredictModels) {
  const fs::path data = write("ok.csv", "u,y\n" + good_rows(100));
  const fs::path none = path("no_output");  // predict writes nothing; never created
  auto model = [&](const std::string& what, const std::string& file, const std::string& text,
                   const std::string& names) {
    const fs::path m = write(file, text);
    expect_rejected({what, "predict --model " + m.string() + " --data " + data.string(), names},
                    none);
  };
  model("empty file", "empty.json", "", "empty.json");
  const std::string good = model_text();
  model("truncated", "trunc.json", good.substr(0, good.size() / 2), "trunc.json");
  model("not an object", "array.json", "[1, 2, 3]\n", "array.json");
  model("wrong type", "type.json", model_text("l", "\"two\""), "'l'");
  model("wrong type in a matrix", "type2.json", model_text("A", "[[\"x\"]]"), "'A'");
  model("null in a matrix", "null.json", model_text("K", "[[null]]"), "'K'");
  model("NaN literal", "nan.json", model_text("A", "[[NaN]]"), "nan.json");
  model("number beyond a double", "huge.json", model_text("A", "[[1e999]]"), "huge.json");
  model("unknown key", "unknown.json", model_text("state_mpa", "[[0.1, 0.2]]"), "state_mpa");
  model("missing key", "missing.json", model_text("A", ""), "'A'");
  model("negative lag", "neg.json", model_text("l", "-1"), "'l'");
  model("negative order", "neg2.json", model_text("n", "-2"), "'n'");
  model("fractional order", "frac.json", model_text("n", "1.5"), "'n'");
  model("huge lag", "hugel.json", model_text("l", "1000000000"), "'l'");
  model("lag beyond 64 bits", "hugel2.json", model_text("l", "18446744073709551616"),
        "hugel2.json");
  model("huge order without rows", "hugen.json", model_text("n", "100000"), "hugen.json");
  model("wrong shape", "shape.json", model_text("B", "[[1.0, 2.0]]"), "'B'");
  model("ragged matrix", "ragged.json", model_text("state_map", "[[0.1], [0.2, 0.3]]"),
        "'state_map'");
  model("m that contradicts u_mean", "m.json", model_text("m", "3"), "'m'");
  model("invalid UTF-8 in a name", "utf8.json", model_text("output_names", "[\"y\xff\"]"),
        "utf8.json");
  model("overflowing predictions", "explode.json", model_text("A", "[[1e300]]"), "explode.json");
  {
    // A - K C = 0: the one-step predictor is finite, the free run's C A^t overflows.
    std::string unstable = model_text("A", "[[1e10]]");
    unstable.replace(unstable.find("[[0.2]]"), 7, "[[1e10]]");
    model("a free run whose regression overflows", "unstable.json", unstable, "unstable.json");
  }
  expect_rejected({"a directory as the model",
                   "predict --model " + path("a_directory").string() + " --data " + data.string(),
                   "a_directory"},
                  none);
  expect_rejected(
      {"a model that does not exist",
       "predict --model " + path("nope.json").string() + " --data " + data.string(), "nope.json"},
      none);
  const fs::path m = write("good.json", good);
  for (const Case& c : std::vector<Case>{
           {"data without the model's columns",
            "predict --model " + m.string() + " --data " +
                write("other.csv", "a,b\n1,2\n2,3\n").string(),
            "'u'"},
           {"data shorter than the lag",
            "predict --model " +
                write("l5.json",
                      model_text("l", "5").replace(model_text("l", "5").find("[[0.1, 0.2]]"), 12,
                                                   "[[0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, "
                                                   "0.8, 0.9, 1.0]]"))
                    .string() +
                " --data " + write("short.csv", "u,y\n1,2\n2,3\n").string(),
            "l = 5"},
           {"a directory as the data",
            "predict --model " + m.string() + " --data " + path("a_directory").string(),
            "a_directory"},
       }) {
    expect_rejected(c, none);
  }
}

// ---- run directories: `cvarl report` ----------------------------------------

TEST_F(BadInput, ReportRunDirectories) {
  auto run_dir = [&](const std::string& name, const std::string& results) {
    fs::create_directories(path(name));
    std::ofstream(path(name) / "results.json", std::ios::binary) << results;
    return path(name);
  };
  auto report = [&](const std::string& what, const fs::path& dir, const std::string& names) {
    expect_rejected({what, "report --no-gif " + dir.string(), names}, dir / "report.html");
  };
  report("empty results.json", run_dir("empty", ""), "results.json");
  report("truncated results.json", run_dir("trunc", "{\"table1\": [{\"phase\": \"sim"),
         "results.json");
  report("a number beyond a double", run_dir("huge", "{\"table1\": [], \"x\": 1e999}"),
         "results.json");
  report("invalid UTF-8", run_dir("utf8", "{\"table1\": [\"\xff\"]}"), "results.json");
  const std::string head = R"({"format": "cvarl.results", "schema_version": 3, "seed": 1, )";
  report("wrong type", run_dir("type", head + R"("table1": 3})"), "table1");
  report("an older schema", run_dir("old", R"({"format": "cvarl.results", "version": 1})"),
         "schema_version");
  report("an unknown schema version",
         run_dir("unknown_version", R"({"format": "cvarl.results", "schema_version": 7})"),
         "unsupported schema version 7");
  fs::create_directories(path("dir_results") / "results.json");
  report("a directory as results.json", path("dir_results"), "results.json");
  report("no results.json", path("a_directory"), "results.json");
  report("a run directory that does not exist", path("nope"), "nope");
  expect_rejected(
      {"a file as the run directory", "report " + write("a_file", "x\n").string(), "a_file"},
      path("no_output"));
}

// ---- run directories: `cvarl summarize` -------------------------------------

TEST_F(BadInput, SummarizeRunDirectories) {
  auto run_dir = [&](const std::string& name, const std::string& results) {
    fs::create_directories(path(name));
    std::ofstream(path(name) / "results.json", std::ios::binary) << results;
    return path(name).string();
  };
  // The smallest results.json `cvarl summarize` reads, of seed `seed`.
  auto results = [](int seed) {
    const std::string batch =
        R"({"trials": 1, "shoot_success": 0, "pass_success": 0, "clean_pass": 0, )"
        R"("collisions": 0, "avg_steps": 5, "shooter_still": 0, "shooter_wall_steps": 0, )"
        R"("collisions_after_pass": 0, "ball_wall_steps": 0, "ball_corner_steps": 0, )"
        R"("endings": {"goal": 0, "ball_out": 0, "ball_escaped": 0, "no_pass": 1, )"
        R"("untouched_after_pass": 0, "touched_no_goal": 0}})";
    return R"({"format": "cvarl.results", "schema_version": 3, "seed": )" + std::to_string(seed) +
           R"(, "table1": [], "evaluation": {"sim": )" + batch + R"(}, "comparison": {"cva": )" +
           batch + "}}";
  };
  const std::string one = run_dir("one", results(1));
  const std::string twin = run_dir("twin", results(1));
  const fs::path out = path("summary.md");
  const std::string to = " --out " + out.string();
  for (const Case& c : std::vector<Case>{
           {"no run directory", "summarize" + to, "DIR"},
           {"a run directory that does not exist", "summarize " + path("nope").string() + to,
            "nope"},
           {"truncated results.json", "summarize " + run_dir("trunc", "{\"seed\": 1, ") + to,
            "trunc"},
           {"two runs of one seed", "summarize " + one + " " + twin + to, "twin"},
           {"--against with no seed in common",
            "summarize " + one + " --against " + run_dir("other", results(2)) + to, "other"},
           {"an unknown schema version",
            "summarize " + one + " " +
                run_dir("v4", std::string(results(3))
                                  .replace(results(3).find("\"schema_version\": 3"), 19,
                                           "\"schema_version\": 4")) +
                to,
            "v4"},
       }) {
    expect_rejected(c, out);
  }
}

// ---- `cvarl simulate` and `cvarl bench` ----------------------------------------

TEST_F(BadInput, SimulateAndBench) {
  const fs::path out = path("sim.csv");
  const fs::path cfg = write("tiny.toml", text_of(tiny_config()));
  const std::string base = "simulate --config " + cfg.string();
  for (const Case& c : std::vector<Case>{
           {"zero episodes", base + " --episodes 0 --out " + out.string(), "--episodes"},
           {"negative episodes", base + " --episodes -4 --out " + out.string(), "--episodes"},
           {"episodes beyond 32 bits", base + " --episodes 99999999999 --out " + out.string(),
            "--episodes"},
           {"unknown policy", base + " --policy smart --out " + out.string(), "--policy"},
           {"seed not a number", base + " --seed 1.5 --out " + out.string(), "--seed"},
           {"empty config",
            "simulate --config " + write("empty.toml", "").string() + " --out " + out.string(),
            "empty.toml"},
           {"nan in the world",
            "simulate --config " +
                write("nan.toml", tiny_with("world.ball", "radius", "nan")).string() + " --out " +
                out.string(),
            "world.ball.radius"},
           {"huge substeps",
            "simulate --config " +
                write("huge.toml", tiny_with("world", "substeps", "2000000000")).string() +
                " --out " + out.string(),
            "world.substeps"},
           {"a directory as the config",
            "simulate --config " + path("a_directory").string() + " --out " + out.string(),
            "a_directory"},
           {"--out in a missing folder",
            base + " --episodes 1 --out " + (path("no_dir") / "x.csv").string(), "no_dir"},
       }) {
    expect_rejected(c, out);
  }
  const fs::path none = path("no_output");
  for (const Case& c : std::vector<Case>{
           {"negative steps", "bench world --steps -5", "--steps"},
           {"negative seed", "bench world --steps 10 --seed -3", "--seed"},
           {"unknown target", "bench moon", "moon"},
           {"bad config", "bench world --steps 10 --config " + path("nope.toml").string(),
            "nope.toml"},
       }) {
    expect_rejected(c, none);
  }
}

// ---- a newline in a flag's value or a path ----------------------------------

// CLI11 quotes a flag's value as given and
// the readers quote a path as given, so a value holding a newline made the
// error two lines (`--world 'mo<newline>on'`, a --data path with one).
TEST_F(BadInput, NewlinesInFlagsAndPathsStayOnOneLine) {
  const fs::path cfg = write("tiny.toml", text_of(tiny_config()));
  const fs::path data = write("ok.csv", "u,y\n" + good_rows(100));
  const fs::path out = path("out");
  // Single-quoted for the shell, which keeps the newline inside the argument.
  for (const Case& c : std::vector<Case>{
           {"a choice", "run --world 'mo\non' --config " + cfg.string() + " --out " + out.string(),
            "mo\\x0aon"},
           {"a positional argument", "bench 'mo\non'", "mo\\x0aon"},
           {"a path",
            "identify --data '" + path("no\nfile.csv").string() +
                "' --inputs u --outputs y --save " + out.string(),
            "no\\x0afile.csv"},
           {"a column name",
            "identify --data " + data.string() + " --inputs 'u\nx' --outputs y --save " +
                out.string(),
            "'u\\x0ax'"},
           {"a config path",
            "simulate --config '" + path("a\nb.toml").string() + "' --out " + out.string(),
            "a\\x0ab.toml"},
       }) {
    expect_rejected(c, out);
  }
}

}  // namespace
