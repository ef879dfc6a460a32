#include "mrqp/config/config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

namespace mrqp {
namespace {

std::string markString(const std::string& file, const YAML::Mark& mark) {
  if (mark.line < 0) return file;
  return fmt::format("{}:{}:{}", file, mark.line + 1, mark.column + 1);
}

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined()) return "nothing";
  if (node.IsNull()) return "null";
  if (node.IsScalar()) return fmt::format("'{}'", node.Scalar());
  if (node.IsSequence()) return "a list";
  return "a map";
}

}  // namespace

ConfigNode::ConfigNode() : file_(std::make_shared<const std::string>("<none>")) {}

ConfigNode::ConfigNode(YAML::Node node, std::shared_ptr<const std::string> file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

ConfigNode ConfigNode::loadFile(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(fmt::format("{}: cannot open the file", file.string()));
  std::stringstream text;
  text << in.rdbuf();
  return loadString(text.str(), file.string());
}

namespace {

// yaml-cpp keeps both entries of a map key given twice, and lookups see the first: the user's
// second value would be silently ignored. Walked with an explicit stack (deep nesting).
void rejectDuplicateKeys(const YAML::Node& root, const std::string& sourceName) {
  std::vector<YAML::Node> stack{root};
  std::map<std::string, YAML::Mark> seen;
  while (!stack.empty()) {
    const YAML::Node node = stack.back();
    stack.pop_back();
    if (node.IsSequence())
      for (const YAML::Node& item : node) stack.push_back(item);
    if (!node.IsMap()) continue;
    seen.clear();
    for (const auto& kv : node) {
      stack.push_back(kv.second);
      if (!kv.first.IsScalar()) continue;
      const auto [it, fresh] = seen.emplace(kv.first.Scalar(), kv.first.Mark());
      if (!fresh)
        throw ConfigError(fmt::format(
            "{}: key '{}' is given twice (first at line {}, column {}); remove one of them",
            markString(sourceName, kv.first.Mark()), kv.first.Scalar(), it->second.line + 1,
            it->second.column + 1));
    }
  }
}

}  // namespace

ConfigNode ConfigNode::loadString(const std::string& text, const std::string& sourceName) {
  auto name = std::make_shared<const std::string>(sourceName);
  try {
    YAML::Node root = YAML::Load(text);
    rejectDuplicateKeys(root, sourceName);
    return ConfigNode(std::move(root), name, "");
  } catch (const YAML::Exception& e) {
    throw ConfigError(
        fmt::format("{}: YAML syntax error: {}", markString(sourceName, e.mark), e.msg));
  }
}

bool ConfigNode::isDefined() const {
  return node_.IsDefined();
}
bool ConfigNode::isMap() const {
  return node_.IsDefined() && node_.IsMap();
}
bool ConfigNode::isSequence() const {
  return node_.IsDefined() && node_.IsSequence();
}
bool ConfigNode::isScalar() const {
  return node_.IsDefined() && node_.IsScalar();
}
bool ConfigNode::isNull() const {
  return node_.IsDefined() && node_.IsNull();
}

bool ConfigNode::hides(const std::string& key) const {
  return hidden_ && std::find(hidden_->begin(), hidden_->end(), key) != hidden_->end();
}

ConfigNode ConfigNode::without(std::vector<std::string> keys) const {
  ConfigNode c = *this;
  if (hidden_) keys.insert(keys.end(), hidden_->begin(), hidden_->end());
  c.hidden_ = std::make_shared<const std::vector<std::string>>(std::move(keys));
  return c;
}

bool ConfigNode::has(std::string_view key) const {
  if (!isMap()) return false;
  for (const auto& kv : node_)
    if (kv.first.Scalar() == key) return !hides(kv.first.Scalar());
  return false;
}

ConfigNode ConfigNode::child(YAML::Node node, std::string childPath) const {
  ConfigNode c(std::move(node), file_, std::move(childPath));
  c.parentLocation_ = location();
  return c;
}

ConfigNode ConfigNode::operator[](std::string_view key) const {
  std::string p = path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
  if (!isMap()) return child(YAML::Node(YAML::NodeType::Undefined), std::move(p));
  for (const auto& kv : node_)
    if (kv.first.Scalar() == key && !hides(kv.first.Scalar()))
      return child(kv.second, std::move(p));
  return child(YAML::Node(YAML::NodeType::Undefined), std::move(p));
}

ConfigNode ConfigNode::operator[](std::size_t i) const {
  std::string p = fmt::format("{}[{}]", path_, i);
  if (!isSequence() || i >= node_.size())
    return child(YAML::Node(YAML::NodeType::Undefined), std::move(p));
  return child(node_[i], std::move(p));
}

ConfigNode ConfigNode::required(std::string_view key) const {
  ConfigNode c = (*this)[key];
  if (!c.isDefined()) {
    if (!isMap() && isDefined())
      fail(fmt::format("expected a map with key '{}', got {}", key, describe(node_)));
    c.fail("missing required key");
  }
  return c;
}

std::size_t ConfigNode::size() const {
  if (isMap()) return keys().size();
  return isSequence() ? node_.size() : 0;
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> out;
  if (isMap())
    for (const auto& kv : node_)
      if (!hides(kv.first.Scalar())) out.push_back(kv.first.Scalar());
  return out;
}

std::vector<ConfigNode> ConfigNode::elements() const {
  std::vector<ConfigNode> out;
  if (!isDefined()) return out;
  if (!isSequence()) fail(fmt::format("expected a list, got {}", describe(node_)));
  for (std::size_t i = 0; i < node_.size(); ++i) out.push_back((*this)[i]);
  return out;
}

namespace {

template <class T>
T scalarAs(const ConfigNode& n, const YAML::Node& y, const char* what) {
  if (!y.IsDefined()) n.fail("missing required key");
  if (!y.IsScalar()) n.fail(fmt::format("expected {}, got {}", what, describe(y)));
  try {
    return y.as<T>();
  } catch (const YAML::Exception&) {
    n.fail(fmt::format("expected {}, got {}", what, describe(y)));
  }
}

}  // namespace

template <>
bool ConfigNode::as<bool>() const {
  return scalarAs<bool>(*this, node_, "true or false");
}
template <>
int ConfigNode::as<int>() const {
  return scalarAs<int>(*this, node_, "an integer");
}
template <>
std::string ConfigNode::as<std::string>() const {
  return scalarAs<std::string>(*this, node_, "a string");
}
template <>
double ConfigNode::as<double>() const {
  double v = scalarAs<double>(*this, node_, "a number");
  if (std::isnan(v)) fail("expected a number, got NaN");
  // No configurable quantity is infinite (an unbounded one is left out instead): .inf, or a
  // number beyond double's range, is a typo or a corrupt file.
  if (std::isinf(v)) fail(fmt::format("expected a finite number, got {}", node_.Scalar()));
  return v;
}
template <>
std::vector<double> ConfigNode::as<std::vector<double>>() const {
  std::vector<double> out;
  if (!isSequence()) fail(fmt::format("expected a list of numbers, got {}", describe(node_)));
  for (std::size_t i = 0; i < node_.size(); ++i) out.push_back((*this)[i].as<double>());
  return out;
}
template <>
std::vector<std::string> ConfigNode::as<std::vector<std::string>>() const {
  std::vector<std::string> out;
  if (!isSequence()) fail(fmt::format("expected a list of strings, got {}", describe(node_)));
  for (std::size_t i = 0; i < node_.size(); ++i) out.push_back((*this)[i].as<std::string>());
  return out;
}
template <>
Eigen::VectorXd ConfigNode::as<Eigen::VectorXd>() const {
  std::vector<double> v = as<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}
template <>
Eigen::Vector3d ConfigNode::as<Eigen::Vector3d>() const {
  std::vector<double> v = as<std::vector<double>>();
  if (v.size() != 3) fail(fmt::format("expected a list of 3 numbers, got {}", v.size()));
  return {v[0], v[1], v[2]};
}
template <>
Eigen::Vector2d ConfigNode::as<Eigen::Vector2d>() const {
  std::vector<double> v = as<std::vector<double>>();
  if (v.size() != 2) fail(fmt::format("expected a list of 2 numbers, got {}", v.size()));
  return {v[0], v[1]};
}

double ConfigNode::getNonNegative(std::string_view key) const {
  ConfigNode c = required(key);
  double v = c.as<double>();
  if (v < 0) c.fail(fmt::format("expected a non-negative number, got {}", v));
  return v;
}
double ConfigNode::getNonNegative(std::string_view key, double fallback) const {
  return has(key) ? getNonNegative(key) : fallback;
}
double ConfigNode::getPositive(std::string_view key) const {
  ConfigNode c = required(key);
  double v = c.as<double>();
  if (!(v > 0)) c.fail(fmt::format("expected a positive number, got {}", v));
  return v;
}
double ConfigNode::getPositive(std::string_view key, double fallback) const {
  return has(key) ? getPositive(key) : fallback;
}

std::string ConfigNode::getChoice(std::string_view key,
                                  std::initializer_list<std::string_view> choices,
                                  std::string_view fallback) const {
  ConfigNode c = (*this)[key];
  if (!c.isDefined()) {
    if (fallback.empty()) c.fail("missing required key");
    return std::string(fallback);
  }
  std::string v = c.as<std::string>();
  for (auto ch : choices)
    if (ch == v) return v;
  std::string list;
  for (auto ch : choices) list += (list.empty() ? "" : ", ") + std::string(ch);
  c.fail(fmt::format("expected one of {}, got '{}'", list, v));
}

void ConfigNode::checkKeys(const std::vector<std::string>& allowed) const {
  if (!isDefined() || isNull()) return;
  if (!isMap()) fail(fmt::format("expected a map, got {}", describe(node_)));
  for (const auto& kv : node_) {
    const std::string& k = kv.first.Scalar();
    if (hides(k) || std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    ConfigNode bad = child(kv.second, path_.empty() ? k : path_ + "." + k);
    throw ConfigError(fmt::format("{}: {}: unknown key '{}' (expected one of: {})",
                                  markString(*file_, kv.first.Mark()), bad.path(), k,
                                  list.empty() ? "none" : list));
  }
}

std::string ConfigNode::location() const {
  if (node_.IsDefined() && node_.Mark().line >= 0) return markString(*file_, node_.Mark());
  return parentLocation_.empty() ? *file_ : parentLocation_;
}

const std::string& ConfigNode::file() const {
  return *file_;
}

std::filesystem::path ConfigNode::directory() const {
  if (file_->empty() || file_->front() == '<') return {};
  return std::filesystem::path(*file_).parent_path();
}

std::filesystem::path ConfigNode::resolvePath(const std::string& value) const {
  std::filesystem::path p(value);
  if (p.is_absolute() || directory().empty()) return p;
  return directory() / p;
}

void ConfigNode::fail(const std::string& message) const {
  throw ConfigError(
      fmt::format("{}: {}: {}", location(), path_.empty() ? "<root>" : path_, message));
}

namespace {

// "position[1]" as ("position", 1); an index of -1 when the segment has none. Throws
// ConfigError for a malformed index.
std::pair<std::string, int> indexedKey(const std::string& segment, std::string_view path) {
  const auto open = segment.find('[');
  if (open == std::string::npos) return {segment, -1};
  const std::string digits = segment.substr(open + 1, segment.size() - open - 2);
  if (segment.back() != ']' || open == 0 || digits.empty() ||
      digits.find_first_not_of("0123456789") != std::string::npos)
    throw ConfigError(fmt::format("--set {}: '{}': expected key[index]", path, segment));
  return {segment.substr(0, open), std::stoi(digits)};
}

}  // namespace

void ConfigNode::set(std::string_view dottedPath, const std::string& value) {
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw ConfigError(
        fmt::format("--set {}={}: value is not valid YAML: {}", dottedPath, value, e.msg));
  }
  if (!node_.IsDefined() || node_.IsNull()) node_ = YAML::Node(YAML::NodeType::Map);
  YAML::Node cur = node_;
  std::string walked;
  std::size_t start = 0;
  while (true) {
    std::size_t dot = dottedPath.find('.', start);
    std::string segment(
        dottedPath.substr(start, dot == std::string_view::npos ? dot : dot - start));
    if (segment.empty()) throw ConfigError(fmt::format("--set {}: empty key in path", dottedPath));
    const auto [key, index] = indexedKey(segment, dottedPath);
    if (!cur.IsMap())
      throw ConfigError(fmt::format("--set {}: '{}' is not a map", dottedPath, walked));
    walked += (walked.empty() ? "" : ".") + key;
    if (index >= 0) {
      // An element of a list that is there ("objects.box.position[0]=0.4").
      YAML::Node list = cur[key];
      if (!list.IsSequence() || index >= static_cast<int>(list.size()))
        throw ConfigError(fmt::format("--set {}: '{}' is not a list with an element {}", dottedPath,
                                      walked, index));
      walked += fmt::format("[{}]", index);
      if (dot == std::string_view::npos) {
        list[static_cast<std::size_t>(index)] = parsed;
        return;
      }
      cur.reset(list[static_cast<std::size_t>(index)]);
      start = dot + 1;
      continue;
    }
    if (dot == std::string_view::npos) {
      cur[key] = parsed;
      return;
    }
    YAML::Node next = cur[key];
    if (!next.IsDefined() || next.IsNull()) {
      cur[key] = YAML::Node(YAML::NodeType::Map);
      next = cur[key];
    }
    cur.reset(next);
    start = dot + 1;
  }
}

}  // namespace mrqp
