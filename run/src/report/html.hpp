#pragma once
// Small pieces of the reports' HTML: escaping, base64 data URIs of files beside the report.

#include <filesystem>
#include <string>
#include <string_view>

namespace mrqp::report {

/// `text` with &, <, >, " and ' escaped for HTML text and attribute values.
std::string escape(std::string_view text);
/// Base64 (RFC 4648, with padding) of `bytes`.
std::string base64(std::string_view bytes);
/// `data:<mime>;base64,...` of a file's bytes; "" when it cannot be read.
std::string dataUri(const std::filesystem::path& file, std::string_view mime);
/// The report's style sheet (one <style> element, no external resources).
const char* styleSheet();
/// A <script> that reports, on the browser's console, every embedded image that did not
/// decode and a video that cannot be played: a broken report is visible, not blank.
const char* selfCheckScript();

}  // namespace mrqp::report
