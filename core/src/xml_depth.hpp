#pragma once
// The nesting depth of an XML text, measured before TinyXML parses it: TinyXML parses
// elements recursively, so a few hundred thousand nested elements (a damaged or hostile
// file) would overflow the stack. URDF and MVNX nest fewer than ten levels.

#include <cstddef>
#include <string_view>

namespace mrqp::detail {

/// Deeper than any URDF (a link's geometry nests 4 levels) or MVNX file (5).
inline constexpr int kMaxXmlDepth = 64;

/// Most XML elements open at once anywhere in `text`; the line where that depth is first
/// exceeded goes to `line` when it is above `limit` (the scan stops there).
inline int xmlNestingDepth(std::string_view text, int limit, int& line) {
  int depth = 0, deepest = 0;
  line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (ch == '\n') ++line;
    if (ch != '<' || i + 1 >= text.size()) continue;
    const char next = text[i + 1];
    if (next == '/') {
      --depth;
    } else if (next != '?' && next != '!') {
      // A start tag: self-closing when its '>' follows a '/'.
      const std::size_t close = text.find('>', i);
      if (close == std::string_view::npos) break;
      if (text[close - 1] != '/') ++depth;
      if (depth > deepest) deepest = depth;
      if (deepest > limit) return deepest;
    }
  }
  return deepest;
}

}  // namespace mrqp::detail
