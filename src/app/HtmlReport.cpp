#include "app/HtmlReport.hpp"

#include "core/Error.hpp"

#include <fmt/core.h>

#include <fstream>
#include <iterator>

namespace hf {

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
    case '&':
      out += "&amp;";
      break;
    case '<':
      out += "&lt;";
      break;
    case '>':
      out += "&gt;";
      break;
    case '"':
      out += "&quot;";
      break;
    default:
      out += c;
    }
  }
  return out;
}

namespace {
// RFC 4648 section 4: 3 bytes to 4 characters, '=' padding.
std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t left = bytes.size() - i;
    const unsigned b0 = static_cast<unsigned char>(bytes[i]);
    const unsigned b1 = left > 1 ? static_cast<unsigned char>(bytes[i + 1]) : 0u;
    const unsigned b2 = left > 2 ? static_cast<unsigned char>(bytes[i + 2]) : 0u;
    const unsigned v = (b0 << 16) | (b1 << 8) | b2;
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += left > 1 ? k[(v >> 6) & 63] : '=';
    out += left > 2 ? k[v & 63] : '=';
  }
  return out;
}
} // namespace

std::string png_data_uri(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RunError(path + ": cannot read the figure to embed it in the report");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return "data:image/png;base64," + base64(bytes);
}

std::string html_figure(const std::string& png, const std::string& caption) {
  return fmt::format("<figure><img src=\"{}\" width=\"640\" alt=\"{}\"><figcaption>{}"
                     "</figcaption></figure>\n",
                     png_data_uri(png), html_escape(caption), html_escape(caption));
}

std::string html_page_start(const std::string& title) {
  return fmt::format(
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{}</title>\n"
      "<style>body{{font-family:sans-serif;max-width:1400px;margin:2em}} "
      "td,th{{padding:3px 10px;text-align:left;vertical-align:top}} "
      "table{{border-collapse:collapse}} tr:nth-child(even){{background:#f3f3f3}} "
      "figure{{display:inline-block;margin:0.5em}} pre{{background:#f6f6f6;padding:0.5em;"
      "overflow-x:auto}}</style>\n</head><body>\n",
      html_escape(title));
}

std::string html_page_end() {
  return "<footer><p id=\"figures\"></p></footer>\n"
         "<script>window.addEventListener('load', function () {\n"
         "  var all = document.images, ok = 0;\n"
         "  for (var i = 0; i < all.length; ++i) if (all[i].complete && all[i].naturalWidth > 0) "
         "++ok;\n"
         "  document.body.dataset.figures = ok + '/' + all.length;\n"
         "  document.getElementById('figures').textContent = 'figures: ' + ok + ' of ' + "
         "all.length + ' shown';\n"
         "});</script>\n</body></html>\n";
}

} // namespace hf
