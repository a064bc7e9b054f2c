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
//
// This file: TOML configs and flags (`cvarl run`), CSV data and flags
// (`cvarl identify`); bad_input_files_test.cc the other files.
#include "cli/bad_input.h"

#include <string>

namespace {

using cvarl::testing::BadInput;
using cvarl::testing::Case;
using cvarl::testing::good_rows;
using cvarl::testing::slurp;
using cvarl::testing::text_of;
using cvarl::testing::tiny_config;
using cvarl::testing::tiny_with;
namespace fs = std::filesystem;

// ---- TOML configs: `cvarl run` ---------------------------------------------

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
}  // namespace
