// The bad-input suite (bad_input_test.cc) for model JSON (`cvarl predict`),
// run directories (`cvarl report`, `cvarl summarize`), `cvarl simulate`
// and `cvarl bench`, and newlines in flags and paths.
#include <string>

#include "cli/bad_input.h"

namespace {

using cvarl::testing::BadInput;
using cvarl::testing::Case;
using cvarl::testing::good_rows;
using cvarl::testing::slurp;
using cvarl::testing::text_of;
using cvarl::testing::tiny_config;
using cvarl::testing::tiny_with;
namespace fs = std::filesystem;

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
