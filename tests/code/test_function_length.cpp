// Functions short enough to read at once: no function in core/, apps/, sim/ or run/ is longer
// than 120 lines (a brace-matching reading of the sources: a body starts on a line ending a
// signature with `{` and ends where its braces close).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

constexpr int kMaxLines = 120;

// The line without string and character literals and `//` comments.
std::string code(const std::string& line) {
  std::string out;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == '/' && i + 1 < line.size() && line[i + 1] == '/') break;
    if (c == '"' || c == '\'') {
      for (++i; i < line.size() && line[i] != c; ++i)
        if (line[i] == '\\') ++i;
      out += "\"\"";
      continue;
    }
    out += c;
  }
  return out;
}

bool startsFunction(const std::string& line) {
  static const std::regex signature(
      R"(\)\s*(const)?\s*(noexcept)?\s*(override|final)?\s*(->[^{]*)?\{\s*$)");
  static const std::regex control(R"(^\s*(\}|if|for|while|switch|else|catch|do|try|return)\b)");
  return std::regex_search(line, signature) && !std::regex_search(line, control) &&
         line.find('=') == std::string::npos;
}

struct LongFunction {
  std::string where;
  int lines;
};

void scan(const fs::path& file, std::vector<LongFunction>& out) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(code(l));
  bool inBlockComment = false;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].find("/*") != std::string::npos) inBlockComment = true;
    if (inBlockComment) {
      if (lines[i].find("*/") != std::string::npos) inBlockComment = false;
      continue;
    }
    if (!startsFunction(lines[i])) continue;
    int depth = 0;
    std::size_t j = i;
    for (; j < lines.size(); ++j) {
      for (char c : lines[j]) depth += c == '{' ? 1 : c == '}' ? -1 : 0;
      if (depth <= 0) break;
    }
    const int n = static_cast<int>(j - i + 1);
    if (n > kMaxLines) out.push_back({file.string() + ":" + std::to_string(i + 1), n});
    i = j;  // a body's lambdas are part of it
  }
}

TEST(CodeShape, NoFunctionInTheLibrariesAndAppsIsLongerThan120Lines) {
  std::vector<LongFunction> found;
  int files = 0;
  for (const char* top : {"core", "apps", "sim", "run"}) {
    for (const auto& e : fs::recursive_directory_iterator(fs::path(MRQP_SOURCE_DIR) / top)) {
      const std::string ext = e.path().extension().string();
      if (!e.is_regular_file() || (ext != ".cpp" && ext != ".hpp")) continue;
      ++files;
      scan(e.path(), found);
    }
  }
  EXPECT_GT(files, 100);
  for (const LongFunction& f : found)
    ADD_FAILURE() << f.where << ": a function of " << f.lines << " lines (at most " << kMaxLines
                  << "): split it";
}

// The reading finds a long function (it cannot pass by finding none).
TEST(CodeShape, TheReadingFindsALongFunction) {
  const fs::path file = fs::temp_directory_path() / "mrqp_function_length_probe.cpp";
  {
    std::ofstream out(file);
    out << "int f(int x) {\n";
    for (int i = 0; i < 130; ++i) out << "  x += " << i << ";  // {\n";
    out << "  return x;\n}\nint g() { return 1; }\n";
  }
  std::vector<LongFunction> found;
  scan(file, found);
  fs::remove(file);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].lines, 133);
}

}  // namespace
