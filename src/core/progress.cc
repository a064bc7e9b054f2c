#include "cvarl/core/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <mutex>

namespace cvarl {

namespace {
bool g_quiet = false;
std::mutex g_records_mutex;  // guards records()
std::vector<Progress::Record>& records() {
  static std::vector<Progress::Record> r;
  return r;
}
}  // namespace

std::vector<Progress::Record> Progress::history() {
  std::lock_guard<std::mutex> lock(g_records_mutex);
  return records();
}
void Progress::clear_history() {
  std::lock_guard<std::mutex> lock(g_records_mutex);
  records().clear();
}

void Progress::set_quiet(bool quiet) { g_quiet = quiet; }
bool Progress::quiet() { return g_quiet; }

Progress::Progress(std::string label, std::int64_t total, std::string unit)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total > 0 ? total : 1),
      tty_(::isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() {
  if (!finished_) finish();
}

void Progress::update(std::int64_t done) {
  done_ = done;
  if (g_quiet) return;
  auto now = std::chrono::steady_clock::now();
  auto since = std::chrono::duration<double>(now - last_draw_).count();
  if ((tty_ && since >= 0.1) || (!tty_ && since >= 5.0)) {
    last_draw_ = now;
    draw(false);
  }
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  {
    std::lock_guard<std::mutex> lock(g_records_mutex);
    records().push_back(
        {label_, unit_, done_,
         std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count()});
  }
  if (g_quiet) return;
  draw(true);
}

void Progress::draw(bool final) {
  double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  double rate = secs > 0 ? static_cast<double>(done_) / secs : 0.0;
  double frac = static_cast<double>(done_) / static_cast<double>(total_);
  if (frac > 1) frac = 1;
  double eta = rate > 0 ? static_cast<double>(total_ - done_) / rate : 0.0;
  std::string line;
  if (tty_) {
    constexpr int kWidth = 28;
    int filled = static_cast<int>(frac * kWidth);
    std::string bar(static_cast<size_t>(filled), '#');
    bar.resize(kWidth, '.');
    line = fmt::format("\r{:<22} [{}] {:>3.0f}% {}/{} {} {:.1f}/s ETA {:.0f}s  ", label_, bar,
                       frac * 100, done_, total_, unit_, rate, final ? 0.0 : eta);
    if (final) line += fmt::format("done in {:.1f}s\n", secs);
  } else {
    line = fmt::format(
        "{}: {}/{} {} ({:.0f}%), {:.1f}/s, {}\n", label_, done_, total_, unit_, frac * 100, rate,
        final ? fmt::format("done in {:.1f}s", secs) : fmt::format("ETA {:.0f}s", eta));
  }
  std::fputs(line.c_str(), stderr);
  std::fflush(stderr);
}

}  // namespace cvarl
