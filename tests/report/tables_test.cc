#include "cvarl/report/tables.h"

#include <gtest/gtest.h>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"
#include "report/fixture.h"

namespace cvarl::report {
namespace {

Results fixture_results(const testing::FixtureOptions& o, const std::string& name) {
  const auto dir = testing::make_fixture(name, o);
  return parse_results(read_text_file(dir / "results.json"), "results.json");
}

TEST(Table1, RowsCarryCvarlsNumbersBesideThePapers) {
  const std::string md = to_markdown(table1_doc(fixture_results({}, "table1")));
  // Observer written once per group, as in the paper.
  EXPECT_NE(md.find("| shooter | ball | 2 | 2 | 4 | 4 | 0.31 | 0.23 | 140 | 138 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("|  | goal | 1 | 1 | 2 | 2 | -0.05 | -0.01 | 118 | 121 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| passer | ball | 2 | 2 | 4 | 4 | 0.70 | 0.78 | 150 | 142 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("## real experiments"), std::string::npos);
  EXPECT_NE(md.find("| shooter | ball | 3 | 4 | 4 | 4 | 1.50 | 1.88 | 260 | 284 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("|  | goal | 1 | 1 | 3 | 3 | -1.20 | -1.73 | -700 | -817 |"), std::string::npos)
      << md;
  // The paper's real shooter-passer row, which the fixture lacks.
  EXPECT_NE(md.find("|  | passer | - | 5 | - | 4 | - | 3.43 | - | 329 |"), std::string::npos) << md;
}

TEST(Table1, WithoutTheRealWorldSaysSo) {
  testing::FixtureOptions o;
  o.real = false;
  const std::string md = to_markdown(table1_doc(fixture_results(o, "table1_sim")));
  EXPECT_NE(md.find("No real-environment results in this run"), std::string::npos) << md;
  EXPECT_NE(md.find("| shooter | ball | - | 4 | - | 4 | - | 1.88 | - | 284 |"), std::string::npos)
      << md;
}

TEST(Table2, BeforeAndAfterBesideThePaper) {
  const std::string md = to_markdown(table2_doc(fixture_results({}, "table2")));
  EXPECT_NE(md.find("| success of shooting | 40/100 | 57/100 | 30/50 | 32/50 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| success of passing | 28/100 | 30/100 | 21/50 | 22/50 |"), std::string::npos)
      << md;
  // Clean passes beside the paper's passing row, which has none of them.
  EXPECT_NE(md.find("| success of passing | 28/100 | 30/100 | 21/50 | 22/50 |\n"
                    "| clean passes | 12/100 | - | 9/50 | - |\n"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("clean passes counts those in which such a ball reached the shooter inside "
                    "its camera's field of view"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| number of collisions | 30/100 | 25/100 | 7/50 | 6/50 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| average steps | 590 | 563 | 470 | 483 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| raw | 100 | 35/100 (35%) | 30/100 (30%) | 15/100 (15%) | 20/100 | 520.0 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| real | 50 | 30/50 (60%) | 21/50 (42%) | 10/50 (20%) | 7/50 | 470.0 |"),
            std::string::npos)
      << md;
  // cva first among the methods, then the others by name.
  EXPECT_LT(md.find("| cva | 100"), md.find("| raw | 100"));
  EXPECT_NE(md.find("| shooter_with_passer_models | 4.500 | 20 |"), std::string::npos) << md;
  // The fixture's run transferred with "keep": the intro says what that means.
  EXPECT_NE(md.find("on the state of the simulation's models (transfer = \"keep\";"),
            std::string::npos)
      << md;
}

TEST(Table2, SaysHowTheTrialsEnded) {
  const std::string md = to_markdown(table2_doc(fixture_results({}, "table2_endings")));
  // The last four columns: the trials with a shooter standing still after
  // the pass, the share of the steps with a shooter at a wall (1000 of 50 x
  // 470), the collisions after the pass of all, and the ball's share of the
  // steps at a wall and in a corner.
  EXPECT_NE(
      md.find("| simulation | 100 | 61 | 9 | 0 | 20 | 4 | 6 | 0 | 0 % | 0 of 12 | 0 % / 0 % |"),
      std::string::npos)
      << md;
  EXPECT_NE(md.find("| real, before learning | 100 | 40 | 11 | 3 | 30 | 9 | 7 | 0 | 0 % | 0 of 30 "
                    "| 0 % / 0 % |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| real, after learning | 50 | 30 | 4 | 2 | 7 | 5 | 2 | 6 | 4 % | 3 of 7 | 50 "
                    "% / 10 % |"),
            std::string::npos)
      << md;
}

TEST(Table2, IntroNamesTheTransferRule) {
  Results r;
  r.transfer = "mode";
  std::string md = to_markdown(table2_doc(r));
  EXPECT_NE(md.find("on the re-identified models' state (transfer = \"mode\""), std::string::npos)
      << md;
  r.transfer = "other";  // a rule the report does not know: the general meaning
  md = to_markdown(table2_doc(r));
  EXPECT_NE(md.find("after learning = after re-identification and re-learning in the real "
                    "environment."),
            std::string::npos)
      << md;
}

TEST(Table2, WithoutTheRealWorldShowsThePaperAndSaysSo) {
  testing::FixtureOptions o;
  o.real = false;
  const std::string md = to_markdown(table2_doc(fixture_results(o, "table2_sim")));
  EXPECT_NE(md.find("No real-environment results in this run"), std::string::npos) << md;
  EXPECT_NE(md.find("| success of shooting | - | 57/100 | - | 32/50 |"), std::string::npos) << md;
}

// results.json's restarts (CVA): a row per learner, a column per turn in
// the order they ran, each column's first best marked; other methods'
// restarts are not shown.
TEST(Table2, ShowsTheLearnersOfEveryTurn) {
  const std::string json = testing::results_with(R"({"restarts": {
    "cva": [{"robot": "passer", "learner": 0, "score": 48},
            {"robot": "passer", "learner": 1, "score": 49.5},
            {"robot": "passer", "learner": 2, "score": 49.5},
            {"robot": "shooter", "learner": 0, "score": 31},
            {"robot": "shooter", "learner": 1, "score": -2},
            {"robot": "shooter", "learner": 2, "score": 12}],
    "raw": [{"robot": "passer", "learner": 0, "score": 7}]}})");
  const Results r = parse_results(json, "results.json");
  ASSERT_EQ(r.learners.size(), 6u);
  const std::string md = to_markdown(table2_doc(r));
  EXPECT_NE(md.find("| learner | passer | shooter |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 0 | 48.0 | 31.0 * |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 1 | 49.5 * | -2.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 2 | 49.5 | 12.0 |"), std::string::npos) << md;
  EXPECT_EQ(md.find("7.0"), std::string::npos) << md;
  // Without restarts the table is left out; a bad entry names its key.
  EXPECT_EQ(to_markdown(table2_doc(parse_results(testing::results_with("{}"), "r.json")))
                .find("learners (restarts)"),
            std::string::npos);
  try {
    parse_results(
        testing::results_with(R"({"restarts": {"cva": [{"robot": "passer", "learner": 0}]}})"),
        "r.json");
    FAIL() << "no error for an entry without a score";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("restarts.cva[0].score"), std::string::npos) << e.what();
  }
}

TEST(TablesHtml, EscapesAndMarksThePaperColumns) {
  TableDoc d;
  d.heading = "a<b";
  d.tables.push_back({"t", "", {"x", "x (paper)"}, {{"1&2", "3"}}});
  const std::string html = to_html(d);
  EXPECT_NE(html.find("<h2>a&lt;b</h2>"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"l\">1&amp;2</td><td class=\"paper\">3</td>"), std::string::npos)
      << html;
}

}  // namespace
}  // namespace cvarl::report
