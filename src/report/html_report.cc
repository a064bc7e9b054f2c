#include "cvarl/report/html_report.h"

#include <cmark-gfm-core-extensions.h>
#include <cmark-gfm.h>
#include <fmt/format.h>

#include <cstdlib>
#include <memory>

#include "report/text_util.h"

namespace cvarl::report {

namespace {

using internal::base64_encode;
using internal::html_escape;

constexpr const char* kStyle = R"css(
:root { --ink: #1d2430; --muted: #5b6473; --line: #d9dee5; --accent: #0b5fa5; --paper: #7a5a00; }
* { box-sizing: border-box; }
body { margin: 0; font: 15px/1.5 system-ui, -apple-system, "Segoe UI", "DejaVu Sans", sans-serif;
       color: var(--ink); background: #f6f7f9; }
header { background: #17324d; color: #fff; padding: 18px 32px; }
header h1 { margin: 0; font-size: 22px; }
header p { margin: 4px 0 0; color: #c8d6e5; }
nav { background: #fff; border-bottom: 1px solid var(--line); padding: 8px 32px; position: sticky; top: 0; }
nav a { color: var(--accent); margin-right: 18px; text-decoration: none; font-weight: 600; }
main { max-width: 1320px; margin: 0 auto; padding: 8px 32px 48px; }
section { background: #fff; border: 1px solid var(--line); border-radius: 6px; padding: 8px 24px 20px;
          margin: 20px 0; }
h2 { font-size: 19px; border-bottom: 1px solid var(--line); padding-bottom: 6px; }
h3 { font-size: 16px; margin: 18px 0 6px; }
table { border-collapse: collapse; margin: 6px 0 14px; font-variant-numeric: tabular-nums; }
th, td { border: 1px solid var(--line); padding: 4px 10px; text-align: right; }
th { background: #eef2f6; }
th.l, td.l { text-align: left; }
th.paper, td.paper { color: var(--paper); background: #fdf8ea; }
p.note { color: var(--muted); font-style: italic; }
.figures { display: flex; flex-wrap: wrap; gap: 18px; }
figure { margin: 0; max-width: 100%; }
figure img { max-width: 100%; height: auto; border: 1px solid var(--line); display: block; }
figcaption { color: var(--muted); font-size: 13px; max-width: 660px; margin-top: 4px; }
figcaption b { color: var(--ink); }
pre { background: #f3f5f8; border: 1px solid var(--line); padding: 10px; overflow-x: auto; font-size: 13px; }
)css";

// Counts errors and rendered images; results land on <body> after load.
constexpr const char* kCheckScript = R"js(
(function () {
  var errors = 0;
  window.addEventListener('error', function () { errors++; }, true);
  var consoleError = console.error;
  console.error = function () { errors++; return consoleError.apply(console, arguments); };
  window.addEventListener('load', function () {
    var imgs = document.getElementsByTagName('img'), ok = 0;
    for (var i = 0; i < imgs.length; i++) {
      var r = imgs[i].getBoundingClientRect();
      if (imgs[i].complete && imgs[i].naturalWidth > 0 && r.width > 0 && r.height > 0) ok++;
    }
    document.body.setAttribute('data-figures', ok + '/' + imgs.length);
    document.body.setAttribute('data-errors', String(errors));
  });
})();
)js";

void flatten(const nlohmann::json& j, const std::string& prefix,
             std::vector<std::pair<std::string, std::string>>& out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) flatten(v, prefix.empty() ? k : prefix + "." + k, out);
  } else if (j.is_string()) {
    out.emplace_back(prefix, j.get<std::string>());
  } else if (j.is_number_float()) {
    out.emplace_back(prefix, fmt::format("{:.3f}", j.get<double>()));
  } else {
    out.emplace_back(prefix, j.dump());
  }
}

std::string image_html(const HtmlImage& im) {
  std::string out = "<figure>\n";
  if (!im.title.empty()) out += "<h3>" + html_escape(im.title) + "</h3>\n";
  out += fmt::format("<img src=\"data:{};base64,{}\" width=\"{}\" height=\"{}\" alt=\"{}\">\n",
                     im.mime, base64_encode(im.bytes), im.width, im.height, html_escape(im.title));
  if (!im.caption.empty()) out += "<figcaption>" + html_escape(im.caption) + "</figcaption>\n";
  out += "</figure>\n";
  return out;
}

}  // namespace

std::string render_html(const HtmlReport& r) {
  std::string out;
  out += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  out += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  out += "<title>" + html_escape(r.title) + "</title>\n";
  out += "<style>" + std::string(kStyle) + "</style>\n";
  out += "<script>" + std::string(kCheckScript) + "</script>\n</head>\n<body>\n";
  out += "<header><h1>" + html_escape(r.title) + "</h1>\n";
  out +=
      "<p>Cooperative behaviour acquisition by CVA local predictive models and modular "
      "Q-learning: cvarl's results beside the paper's.</p></header>\n";
  out += "<nav><a href=\"#tables\">Tables</a>";
  for (const auto& s : r.sections) {
    if (!s.images.empty()) out += "<a href=\"#" + s.id + "\">" + html_escape(s.title) + "</a>";
  }
  out += "<a href=\"#config\">Config</a><a href=\"#provenance\">Provenance</a></nav>\n<main>\n";
  out += "<section id=\"tables\">\n" + r.tables_html + "</section>\n";
  for (const auto& s : r.sections) {
    if (s.images.empty()) continue;
    out += "<section id=\"" + s.id + "\">\n<h2>" + html_escape(s.title) + "</h2>\n";
    if (!s.intro.empty()) out += "<p>" + html_escape(s.intro) + "</p>\n";
    out += "<div class=\"figures\">\n";
    for (const auto& im : s.images) out += image_html(im);
    out += "</div>\n</section>\n";
  }
  out += "<section id=\"config\">\n<h2>Config</h2>\n";
  if (r.config_toml.empty()) {
    out += "<p class=\"note\">No config.toml in this run directory.</p>\n";
  } else {
    out += "<p>The resolved configuration of the run (config.toml).</p>\n<pre>" +
           html_escape(r.config_toml) + "</pre>\n";
  }
  out += "</section>\n<section id=\"provenance\">\n<h2>Provenance</h2>\n";
  if (r.provenance.is_null()) {
    out += "<p class=\"note\">No provenance.json in this run directory.</p>\n";
  } else {
    std::vector<std::pair<std::string, std::string>> rows;
    flatten(r.provenance, "", rows);
    out += "<table>\n<tbody>\n";
    for (const auto& [k, v] : rows) {
      out += "<tr><th class=\"l\">" + html_escape(k) + "</th><td class=\"l\">" + html_escape(v) +
             "</td></tr>\n";
    }
    out += "</tbody>\n</table>\n";
  }
  out += "</section>\n</main>\n</body>\n</html>\n";
  return out;
}

std::string markdown_page(const std::string& title, const std::string& markdown) {
  cmark_gfm_core_extensions_ensure_registered();
  const int options = CMARK_OPT_DEFAULT;  // raw HTML is escaped (no CMARK_OPT_UNSAFE)
  std::unique_ptr<cmark_parser, decltype(&cmark_parser_free)> parser(cmark_parser_new(options),
                                                                     &cmark_parser_free);
  if (cmark_syntax_extension* table = cmark_find_syntax_extension("table")) {
    cmark_parser_attach_syntax_extension(parser.get(), table);
  }
  cmark_parser_feed(parser.get(), markdown.data(), markdown.size());
  std::unique_ptr<cmark_node, decltype(&cmark_node_free)> doc(cmark_parser_finish(parser.get()),
                                                              &cmark_node_free);
  char* html =
      cmark_render_html(doc.get(), options, cmark_parser_get_syntax_extensions(parser.get()));
  std::string body(html != nullptr ? html : "");
  std::free(html);
  std::string out;
  out += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  out += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  out += "<title>" + html_escape(title) + "</title>\n";
  out += "<style>" + std::string(kStyle) + "</style>\n</head>\n<body>\n";
  out += "<header><h1>" + html_escape(title) + "</h1></header>\n<main><section>\n";
  out += body;
  out += "</section></main>\n</body>\n</html>\n";
  return out;
}

}  // namespace cvarl::report
