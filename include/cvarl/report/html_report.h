// report.html: one self-contained page per run (tables, figures, replays,
// config and provenance), every image embedded as a base64 data URI, no
// external file, font or script. A small inline script records after load,
// on <body>, how many images rendered with a non-zero size
// (data-figures="ok/total") and how many errors the page raised
// (data-errors), so a headless browser can check the page (docs/report.md).
#pragma once

#include <string>
#include <vector>

#include "cvarl/report/run_data.h"

namespace cvarl::report {

// One embedded image with its caption.
struct HtmlImage {
  std::string title;
  std::string caption;
  std::string mime;   // "image/png" or "image/gif"
  std::string bytes;  // the file's content
  int width = 0, height = 0;
};

// A titled section of images (figures side by side when they fit).
struct HtmlSection {
  std::string id, title, intro;
  std::vector<HtmlImage> images;
};

struct HtmlReport {
  std::string title;
  std::string tables_html;  // from to_html(table1_doc), to_html(table2_doc)
  std::vector<HtmlSection> sections;
  std::string config_toml;
  nlohmann::json provenance;
};

// The whole page. Deterministic: the same report gives the same bytes.
std::string render_html(const HtmlReport& report);

// A self-contained page of `markdown` (GitHub-flavoured, with tables;
// rendered by cmark-gfm) in the report's style: the summaries of runs over
// seeds in report form. Raw HTML in the Markdown is escaped, not passed on.
std::string markdown_page(const std::string& title, const std::string& markdown);

}  // namespace cvarl::report
