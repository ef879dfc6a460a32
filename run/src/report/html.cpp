#include "html.hpp"

#include <fstream>
#include <iterator>

namespace mrqp::report {

std::string escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) switch (c) {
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
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  return out;
}

std::string base64(std::string_view bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 |
                       static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int s : {18, 12, 6, 0}) out += kAlphabet[(v >> s) & 63];
  }
  if (i < bytes.size()) {
    const bool two = i + 1 < bytes.size();
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 |
                       (two ? static_cast<unsigned char>(bytes[i + 1]) << 8 : 0u);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += two ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string dataUri(const std::filesystem::path& file, std::string_view mime) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return "";
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return "data:" + std::string(mime) + ";base64," + base64(bytes);
}

const char* styleSheet() {
  return R"(<style>
body { font: 14px/1.4 "DejaVu Sans", Arial, sans-serif; margin: 0 24px 40px; color: #1b1f24;
       background: #ffffff; max-width: 1000px; }
h1 { font-size: 22px; margin: 18px 0 8px; }
h2 { font-size: 17px; margin: 26px 0 8px; border-bottom: 1px solid #d0d7de; padding-bottom: 3px; }
#outcome { padding: 10px 14px; border-radius: 4px; color: #ffffff; font-size: 17px;
           font-weight: bold; }
#outcome.success { background: #1e8e3e; }
#outcome.failure { background: #c5221f; }
.meta { color: #57606a; margin: 6px 0 0; }
table { border-collapse: collapse; margin: 6px 0; }
td, th { border: 1px solid #d0d7de; padding: 2px 8px; text-align: left; vertical-align: top; }
th { background: #f3f5f7; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
.bad { color: #c5221f; font-weight: bold; }
.snapshots img { width: 320px; margin: 0 6px 6px 0; border: 1px solid #d0d7de; }
.snapshots figure { display: inline-block; margin: 0; }
figcaption { font-size: 12px; color: #57606a; }
svg text { font-family: "DejaVu Sans", Arial, sans-serif; }
video { width: 640px; border: 1px solid #d0d7de; }
.cell-ok { background: #a8dab5; } .cell-mixed { background: #fde293; }
.cell-fail { background: #f6aea9; } .cell-error { background: #bdc1c6; }
</style>)";
}

const char* selfCheckScript() {
  return R"(<script>
window.addEventListener("load", () => {
  for (const img of document.images)
    if (!(img.complete && img.naturalWidth > 0))
      console.error("report: an image did not load: " + (img.alt || img.src.slice(0, 60)));
});
for (const v of document.querySelectorAll("video"))
  v.addEventListener("error", () =>
    console.error("report: the video cannot be played: " + (v.error ? v.error.message : "")));
</script>
)";
}

}  // namespace mrqp::report
