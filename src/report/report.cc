#include "cvarl/report/report.h"

#include <fmt/format.h>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"
#include "cvarl/core/progress.h"
#include "cvarl/report/camera_strip.h"
#include "cvarl/report/canvas.h"
#include "cvarl/report/curves_figure.h"
#include "cvarl/report/html_report.h"
#include "cvarl/report/order_figure.h"
#include "cvarl/report/run_data.h"
#include "cvarl/report/tables.h"
#include "cvarl/report/topview.h"

namespace cvarl::report {

namespace fs = std::filesystem;

namespace {

void make_dir(const fs::path& p) {
  std::error_code ec;
  fs::create_directories(p, ec);
  if (!fs::is_directory(p, ec)) throw InputError(p.string() + ": cannot create the directory");
}

class Writer {
 public:
  explicit Writer(fs::path dir) : dir_(std::move(dir)) {}

  // Writes figures/<stem>.png and .svg, returns the PNG's image for the page.
  HtmlImage figure(const std::string& stem, const Figure& f, std::string title,
                   std::string caption) {
    const fs::path base = dir_ / "figures" / stem;
    std::string png = render_png(f.width, f.height, f.draw);
    write_file_atomic(fs::path(base).concat(".png"), png);
    write_file_atomic(fs::path(base).concat(".svg"), render_svg(f.width, f.height, f.draw));
    files_.push_back(fs::path(base).concat(".png"));
    files_.push_back(fs::path(base).concat(".svg"));
    caption += fmt::format(" (figures/{0}.png, figures/{0}.svg)", stem);
    return {std::move(title), std::move(caption), "image/png", std::move(png), f.width, f.height};
  }

  HtmlImage gif(const fs::path& rel, std::string bytes, std::string title, std::string caption,
                int w, int h) {
    write_file_atomic(dir_ / rel, bytes);
    files_.push_back(dir_ / rel);
    caption += " (" + rel.string() + ")";
    return {std::move(title), std::move(caption), "image/gif", std::move(bytes), w, h};
  }

  void text(const std::string& name, const std::string& content) {
    write_file_atomic(dir_ / name, content);
    files_.push_back(dir_ / name);
  }

  std::vector<fs::path>& files() { return files_; }

 private:
  fs::path dir_;
  std::vector<fs::path> files_;
};

const Replay* replay_named(const RunData& d, const std::string& name) {
  for (const auto& r : d.replays) {
    if (r.name == name) return &r;
  }
  return nullptr;
}

// Reads a GIF's logical screen size from its header.
std::pair<int, int> gif_size(const std::string& b) {
  if (b.size() < 10) return {0, 0};
  auto u16 = [&](std::size_t i) {
    return static_cast<int>(static_cast<unsigned char>(b[i]) | static_cast<unsigned char>(b[i + 1])
                                                                   << 8);
  };
  return {u16(6), u16(8)};
}

}  // namespace

ReportOutput write_report(const fs::path& run_dir, const ReportOptions& options) {
  const RunData d = load_run(run_dir);
  make_dir(run_dir / "figures");
  Writer w(run_dir);
  const std::size_t work = 4 + d.replays.size() * (options.gifs ? 2 : 1) + d.cameras.size() * 2;
  Progress progress("report", static_cast<std::int64_t>(work), "items");
  std::size_t done = 0;
  auto tick = [&] { progress.update(static_cast<std::int64_t>(++done)); };

  const TableDoc t1 = table1_doc(d.results), t2 = table2_doc(d.results);
  w.text("table1.md", to_markdown(t1));
  w.text("table2.md", to_markdown(t2));
  tick();

  HtmlReport page;
  fs::path abs_dir = fs::absolute(run_dir).lexically_normal();
  if (abs_dir.filename().empty()) abs_dir = abs_dir.parent_path();
  page.title =
      fmt::format("cvarl report: {} (seed {})", abs_dir.filename().string(), d.results.seed);
  page.tables_html = to_html(t1) + to_html(t2);
  page.config_toml = d.config_toml;
  page.provenance = d.provenance;

  HtmlSection curves{
      "curves",
      "Learning curves",
      "Success rates per window of trials while each robot learns in turn (the passer "
      "with the shooter standing still, then the shooter), for each method.",
      {}};
  if (Figure f = learning_curves_figure(d.curves); f.width > 0) {
    curves.images.push_back(
        w.figure("learning_curves", f, "Success per window",
                 "Fraction of the trials in each window that scored a goal, made a "
                 "pass, or had a collision (dashed); x is the trials done."));
  }
  if (Figure f = learning_steps_figure(d.curves); f.width > 0) {
    curves.images.push_back(
        w.figure("learning_steps", f, "Steps per trial",
                 "Average trial length per window; shorter means the task is done "
                 "sooner (a trial also ends at the step limit)."));
  }
  tick();

  HtmlSection orders{
      "orders",
      "Order selection (Table 1)",
      "For each observer-target pair: AIC and log|R| against the state order n, one line "
      "per history length l; the ring marks the (l, n) cvarl chose.",
      {}};
  for (const std::string phase : {"simulation", "real"}) {
    const std::string env = phase == "real" ? "real experiments" : "computer simulation";
    if (Figure f = order_selection_figure(d.results.table1, phase, OrderQuantity::kAic);
        f.width > 0) {
      orders.images.push_back(
          w.figure("order_aic_" + phase, f, "AIC, " + env,
                   "AIC = prediction error plus the price of the parameters; the "
                   "minimum picks n."));
    }
    if (Figure f = order_selection_figure(d.results.table1, phase, OrderQuantity::kLogDetR);
        f.width > 0) {
      orders.images.push_back(
          w.figure("order_logdet_" + phase, f, "log|R|, " + env,
                   "Log-determinant of the prediction-error covariance; it falls as "
                   "n grows, until the extra states only fit noise."));
    }
  }
  tick();

  HtmlSection trials{
      "trials",
      "Sample trials (Figure 7(a))",
      "Top views of sample trials: paths of both robots and the ball, events where they "
      "happened; beside each, its animated replay.",
      {}};
  for (const auto& r : d.replays) {
    trials.images.push_back(
        w.figure("topview_" + r.name, topview_figure(r), "Top view: " + r.name,
                 "Solid lines: robot paths; dashed: the ball; triangle: pass, star: "
                 "goal, cross: collision, square: ball out."));
    tick();
    if (options.gifs) {
      std::string bytes = topview_gif(r, options.gif);
      auto [gw, gh] = gif_size(bytes);
      trials.images.push_back(
          w.gif(fs::path("replays") / (r.name + ".gif"), std::move(bytes), "Replay: " + r.name,
                fmt::format("Every {} step(s); the last frame holds.", options.gif.every), gw, gh));
      tick();
    }
  }

  HtmlSection cameras{
      "cameras",
      "Camera views (Figure 7(b))",
      "Each robot's camera at key moments of a real-environment trial, the segmentation "
      "drawn over from the features the robot got.",
      {}};
  for (const auto& c : d.cameras) {
    const Replay* replay = replay_named(d, c.name);
    if (Figure f = camera_strip_figure(c, replay); f.width > 0) {
      cameras.images.push_back(
          w.figure("camera_" + c.name, f, "Cameras: " + c.name,
                   "Rows: robots; columns: key moments (first, events, last). Orange: "
                   "ball box; cyan: goal mouth corners and centroid; magenta: the "
                   "other robot's box and heading cue."));
    }
    tick();
    if (options.gifs) {
      std::string bytes = camera_gif(c, options.gif);
      if (!bytes.empty()) {
        make_dir(run_dir / "replays");
        auto [gw, gh] = gif_size(bytes);
        cameras.images.push_back(w.gif(fs::path("replays") / (c.name + "_cameras.gif"),
                                       std::move(bytes), "Camera replay: " + c.name,
                                       "The cameras side by side, with the overlay.", gw, gh));
      }
    }
    tick();
  }
  page.sections = {std::move(curves), std::move(orders), std::move(trials), std::move(cameras)};
  w.text("report.html", render_html(page));
  tick();
  progress.finish();

  ReportOutput out;
  out.html = run_dir / "report.html";
  out.files = std::move(w.files());
  return out;
}

}  // namespace cvarl::report
