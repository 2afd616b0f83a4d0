#pragma once
// Pieces shared by the reports heapflow writes (report.html of `demo` and of
// `reproduce`): one file that can be moved, mailed or opened from anywhere,
// so its figures are embedded, not linked.
#include <string>

namespace hf {

// &, <, > and " as entities.
std::string html_escape(const std::string& text);

// A PNG file as a data: URI (RFC 2397, base64 of RFC 4648). Throws RunError
// if the file cannot be read.
std::string png_data_uri(const std::string& path);

// <figure> with the embedded PNG and a caption (escaped).
std::string html_figure(const std::string& png, const std::string& caption);

// The page's start (title escaped, the shared style) and end. The end holds a
// script that, once the page has loaded, writes "figures: K of N shown" in
// the footer and sets <body data-figures="K/N">, counting images that
// decoded: a broken figure shows at a glance, and tests read it.
std::string html_page_start(const std::string& title);
std::string html_page_end();

} // namespace hf
