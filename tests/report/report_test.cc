#include "cvarl/report/report.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <regex>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"
#include "cvarl/core/progress.h"
#include "report/fixture.h"

namespace cvarl::report {
namespace {

namespace fs = std::filesystem;

int count_of(const std::string& s, const std::string& what) {
  int n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

class ReportTest : public ::testing::Test {
 protected:
  void SetUp() override { Progress::set_quiet(true); }
};

TEST_F(ReportTest, WritesEveryPartOfAFullRun) {
  const auto dir = testing::make_fixture("full");
  const auto out = write_report(dir);
  for (const char* f :
       {"table1.md", "table2.md", "report.html", "figures/learning_curves.png",
        "figures/learning_curves.svg", "figures/learning_steps.png",
        "figures/order_aic_simulation.png", "figures/order_logdet_simulation.svg",
        "figures/order_aic_real.png", "figures/topview_sim_eval_0.png",
        "figures/topview_real_after_0.svg", "figures/camera_real_after_0.png",
        "replays/sim_eval_0.gif", "replays/real_after_0.gif", "replays/real_after_0_cameras.gif"}) {
    EXPECT_TRUE(fs::is_regular_file(dir / f)) << f;
    EXPECT_GT(fs::file_size(dir / f), 100u) << f;
  }
  EXPECT_EQ(out.files.size(), 2u + 2u * 9u + 3u + 1u);  // md, figures (png+svg), gifs, html
  const std::string html = read_text_file(dir / "report.html");
  // 9 figures + 3 GIFs, all embedded; nothing loaded from elsewhere.
  EXPECT_EQ(count_of(html, "<img "), 12);
  EXPECT_EQ(count_of(html, "src=\"data:image/"), 12);
  EXPECT_EQ(count_of(html, "http://") + count_of(html, "https://"), 0);
  EXPECT_EQ(count_of(html, "<link"), 0);
  EXPECT_NE(html.find("<td>40/100</td><td class=\"paper\">57/100</td>"), std::string::npos);
  EXPECT_NE(html.find("<tr><td class=\"l\">clean passes</td><td>12/100</td><td "
                      "class=\"paper\">-</td><td>9/50</td><td class=\"paper\">-</td></tr>"),
            std::string::npos);
  EXPECT_NE(html.find("0123abc"), std::string::npos);       // provenance
  EXPECT_NE(html.find("trials = 100"), std::string::npos);  // config
}

TEST_F(ReportTest, ASimulationOnlyRunHasNoCameraPartsAndSaysSo) {
  testing::FixtureOptions o;
  o.real = false;
  const auto dir = testing::make_fixture("sim_only", o);
  fs::remove(dir / "curves.csv");
  write_report(dir);
  EXPECT_FALSE(fs::exists(dir / "figures" / "camera_real_after_0.png"));
  EXPECT_FALSE(fs::exists(dir / "figures" / "order_aic_real.png"));
  EXPECT_FALSE(fs::exists(dir / "figures" / "learning_curves.png"));
  EXPECT_TRUE(fs::exists(dir / "replays" / "sim_eval_0.gif"));
  EXPECT_NE(read_text_file(dir / "table2.md").find("No real-environment results"),
            std::string::npos);
  const std::string html = read_text_file(dir / "report.html");
  EXPECT_EQ(count_of(html, "<img "), 4);  // order AIC + log|R| (sim), top view, its GIF
}

TEST_F(ReportTest, NoGifOptionSkipsReplays) {
  const auto dir = testing::make_fixture("no_gif");
  ReportOptions o;
  o.gifs = false;
  write_report(dir, o);
  EXPECT_FALSE(fs::exists(dir / "replays" / "sim_eval_0.gif"));
  EXPECT_TRUE(fs::exists(dir / "figures" / "topview_sim_eval_0.png"));
}

TEST_F(ReportTest, SameRunDirectoryGivesByteIdenticalFiles) {
  const auto a = testing::make_fixture("determinism_a", {}, "run");
  const auto b = testing::make_fixture("determinism_b", {}, "run");
  const auto out_a = write_report(a);
  const auto out_b = write_report(b);
  ASSERT_EQ(out_a.files.size(), out_b.files.size());
  for (std::size_t i = 0; i < out_a.files.size(); ++i) {
    const auto rel = fs::relative(out_a.files[i], a);
    EXPECT_EQ(rel, fs::relative(out_b.files[i], b));
    EXPECT_TRUE(read_text_file(out_a.files[i]) == read_text_file(out_b.files[i])) << rel;
  }
  // And again over the same directory.
  const std::string before = read_text_file(a / "report.html");
  write_report(a);
  EXPECT_TRUE(before == read_text_file(a / "report.html"));
}

TEST_F(ReportTest, MalformedResultsIsAnInputError) {
  const auto dir = testing::make_fixture("malformed");
  std::ofstream(dir / "results.json")
      << testing::results_with(R"({"table1": [{"phase": "simulation", "observer": "shooter"}]})");
  try {
    write_report(dir);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir / "results.json").string() + ": key 'table1[0].target': missing");
  }
  EXPECT_FALSE(fs::exists(dir / "report.html"));
}

// The program itself: exit codes and one-line errors (skipped when the
// cvarl binary has not been built).
TEST_F(ReportTest, CommandLineExitCodes) {
  if (!fs::exists(CVARL_BINARY)) GTEST_SKIP() << CVARL_BINARY << " not built";
  const auto dir = testing::make_fixture("cli");
  const fs::path err = dir.parent_path() / "stderr.txt";
  const std::string bin = CVARL_BINARY;
  EXPECT_EQ(std::system((bin + " -q report " + dir.string() + " 2>" + err.string()).c_str()), 0);
  EXPECT_TRUE(fs::exists(dir / "report.html"));
  std::ofstream(dir / "results.json") << testing::results_with(R"({"table1": 3})");
  const int rc = std::system((bin + " report " + dir.string() + " 2>" + err.string()).c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  const std::string msg = read_text_file(err);
  EXPECT_EQ(count_of(msg, "\n"), 1) << msg;
  EXPECT_NE(msg.find("results.json: key 'table1': expected an array, got number"),
            std::string::npos)
      << msg;
  // Another schema version: refused by report and summarize alike, in one line.
  std::ofstream(dir / "results.json") << testing::results_with(R"({"schema_version": 4})");
  for (const std::string command : {" report ", " summarize "}) {
    const int code = std::system((bin + command + dir.string() + " 2>" + err.string()).c_str());
    ASSERT_TRUE(WIFEXITED(code));
    EXPECT_EQ(WEXITSTATUS(code), 2) << command;
    const std::string line = read_text_file(err);
    EXPECT_EQ(count_of(line, "\n"), 1) << line;
    EXPECT_NE(line.find("results.json: key 'schema_version': unsupported schema version 4 (this "
                        "cvarl reads 3)"),
              std::string::npos)
        << line;
  }
  const std::string help_file = (dir.parent_path() / "help.txt").string();
  EXPECT_EQ(std::system((bin + " report --help >" + help_file).c_str()), 0);
  EXPECT_NE(read_text_file(help_file).find("Example: cvarl report"), std::string::npos);
}

}  // namespace
}  // namespace cvarl::report
