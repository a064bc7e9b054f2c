// Opens report.html in headless Chromium: it must load with no errors, every
// image must render with a non-zero size, and a screenshot is saved.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <regex>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/progress.h"
#include "cvarl/report/html_report.h"
#include "cvarl/report/report.h"
#include "report/fixture.h"

namespace cvarl::report {
namespace {

namespace fs = std::filesystem;

constexpr const char* kChromium = "/usr/bin/chromium";

struct PageCheck {
  int rc = -1;
  std::string figures;  // "ok/total" from data-figures
  std::string errors;   // from data-errors
  std::string log;      // chromium's stderr
};

std::string chromium_command(const fs::path& profile, const std::string& extra) {
  return std::string("timeout 120 ") + kChromium +
         " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
         " --disable-background-networking --disable-component-update --disable-sync"
         " --user-data-dir=" +
         profile.string() + " --enable-logging=stderr --v=0 " + extra;
}

PageCheck check_page(const fs::path& html, const fs::path& work) {
  fs::create_directories(work);
  const fs::path dom = work / "dom.html", log = work / "chromium.log";
  PageCheck c;
  c.rc = std::system(
      (chromium_command(work / "profile-dom", "--virtual-time-budget=5000 --dump-dom file://" +
                                                  fs::absolute(html).string()) +
       " >" + dom.string() + " 2>" + log.string())
          .c_str());
  const std::string page = read_text_file(dom);
  std::smatch m;
  if (std::regex_search(page, m, std::regex("data-figures=\"([0-9]+/[0-9]+)\""))) c.figures = m[1];
  if (std::regex_search(page, m, std::regex("data-errors=\"([0-9]+)\""))) c.errors = m[1];
  c.log = read_text_file(log);
  return c;
}

bool console_error_in(const std::string& log) {
  std::istringstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find("CONSOLE") != std::string::npos &&
        (line.find("Uncaught") != std::string::npos || line.find("rror") != std::string::npos)) {
      return true;
    }
  }
  return false;
}

TEST(Chromium, ReportLoadsCleanlyAndEveryFigureHasASize) {
  if (!fs::exists(kChromium))
    GTEST_SKIP() << kChromium << " is not installed (scripts/install-deps.sh installs it)";
  Progress::set_quiet(true);
  const auto dir = testing::make_fixture("chromium");
  write_report(dir);
  const PageCheck c = check_page(dir / "report.html", dir.parent_path());
  ASSERT_EQ(c.rc, 0) << c.log;
  EXPECT_EQ(c.figures, "12/12") << c.log;
  EXPECT_EQ(c.errors, "0") << c.log;
  EXPECT_FALSE(console_error_in(c.log)) << c.log;

  // Saved in the working directory (the build tree under ctest), kept.
  const fs::path shot = fs::absolute("report_screenshot.png");
  fs::remove(shot);
  const int rc = std::system(
      (chromium_command(dir.parent_path() / "profile-shot",
                        "--hide-scrollbars --window-size=1200,2000 --screenshot=" + shot.string() +
                            " file://" + fs::absolute(dir / "report.html").string()) +
       " >/dev/null 2>&1")
          .c_str());
  ASSERT_EQ(rc, 0);
  const auto png = testing::read_png(read_text_file(shot));
  EXPECT_EQ(png.width, 1200);
  EXPECT_EQ(png.height, 2000);
  std::printf("screenshot: %s\n", shot.string().c_str());
}

// The check itself can fail: a page with an image that does not decode.
TEST(Chromium, TheCheckCatchesABrokenImage) {
  if (!fs::exists(kChromium)) GTEST_SKIP() << kChromium << " is not installed";
  const fs::path work = testing::scratch_root() / "chromium_broken";
  fs::remove_all(work);
  fs::create_directories(work);
  HtmlReport r;
  r.title = "broken";
  r.sections.push_back(
      {"s",
       "S",
       "",
       {{"bad", "", "image/png", "not a png", 10, 10}, {"bad2", "", "image/gif", "GIF", 5, 5}}});
  write_file_atomic(work / "report.html", render_html(r));
  const PageCheck c = check_page(work / "report.html", work);
  ASSERT_EQ(c.rc, 0) << c.log;
  EXPECT_EQ(c.figures, "0/2") << c.log;
  EXPECT_NE(c.errors, "0") << c.log;
  EXPECT_NE(c.errors, "") << c.log;
}

}  // namespace
}  // namespace cvarl::report
