#pragma once
/// @file
/// YAML access with located errors: every value read through ConfigNode knows its file,
/// line, column and key path, and every error says them.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mrqp/error.hpp"

namespace mrqp {

/// A node of a YAML document together with where it came from.
///
/// Reading a missing required key, a value of the wrong type, or an unknown key throws
/// ConfigError with a message like
/// `configs/stand.yaml:12:7: controller.tasks[1].stiffness: expected a number, got 'fast'`.
class ConfigNode {
 public:
  /// An empty (undefined) node, standing for "no configuration".
  ConfigNode();
  /// Wraps `node` from `file` at key path `path` (empty for the document root).
  ConfigNode(YAML::Node node, std::shared_ptr<const std::string> file, std::string path);

  /// Parses a YAML file. Throws ConfigError naming the file (and line) on failure.
  static ConfigNode loadFile(const std::filesystem::path& file);
  /// Parses YAML text; `sourceName` stands in for a file name in messages.
  static ConfigNode loadString(const std::string& text, const std::string& sourceName = "<string>");

  bool isDefined() const;
  bool isMap() const;
  bool isSequence() const;
  bool isScalar() const;
  bool isNull() const;
  /// Whether a map node has `key`.
  bool has(std::string_view key) const;
  /// Child `key` of a map; an undefined node (not an error) when absent.
  ConfigNode operator[](std::string_view key) const;
  /// Element `i` of a sequence.
  ConfigNode operator[](std::size_t i) const;
  /// Child `key`, which must exist.
  ConfigNode required(std::string_view key) const;
  /// Number of elements of a sequence or map.
  std::size_t size() const;
  /// The keys of a map, in file order.
  std::vector<std::string> keys() const;
  /// The elements of a sequence.
  std::vector<ConfigNode> elements() const;

  /// Value of this node as T (bool, int, double, std::string, Eigen vectors, std::vector<T>).
  template <class T>
  T as() const;
  /// Required child value.
  template <class T>
  T get(std::string_view key) const {
    return required(key).as<T>();
  }
  /// Optional child value with a default.
  template <class T>
  T get(std::string_view key, const T& fallback) const {
    ConfigNode c = (*this)[key];
    return c.isDefined() && !c.isNull() ? c.as<T>() : fallback;
  }
  /// Optional child value.
  template <class T>
  std::optional<T> find(std::string_view key) const {
    ConfigNode c = (*this)[key];
    if (!c.isDefined() || c.isNull()) return std::nullopt;
    return c.as<T>();
  }
  /// A required non-negative number.
  double getNonNegative(std::string_view key) const;
  double getNonNegative(std::string_view key, double fallback) const;
  /// A required strictly positive number.
  double getPositive(std::string_view key) const;
  double getPositive(std::string_view key, double fallback) const;
  /// One of `choices` (e.g. "multi-robot", "single-robot").
  std::string getChoice(std::string_view key, std::initializer_list<std::string_view> choices,
                        std::string_view fallback = {}) const;

  /// Throws ConfigError for the first key of this map not in `allowed` (typos must not pass),
  /// listing the allowed keys.
  void checkKeys(const std::vector<std::string>& allowed) const;

  /// "file:line:column" of this node (or of its parent when the node is absent).
  std::string location() const;
  /// Key path from the document root, e.g. "controller.tasks[2].weight".
  const std::string& path() const { return path_; }
  /// The file this node was read from ("<string>" for text).
  const std::string& file() const;
  /// Directory of the file, for resolving relative paths; empty for strings.
  std::filesystem::path directory() const;
  /// Resolves a path value relative to the directory of the file it was written in.
  std::filesystem::path resolvePath(const std::string& value) const;

  /// Throws ConfigError at this node's location: "<location>: <path>: <message>".
  [[noreturn]] void fail(const std::string& message) const;

  /// Sets `dotted.key.path` to `value` (parsed as YAML), creating maps as needed; used by
  /// `--set key=value`. A segment `key[i]` is element i of a list that exists
  /// (`objects.box.position[0]`). Throws ConfigError when the path crosses a non-map value
  /// or names an element a list does not have.
  void set(std::string_view dottedPath, const std::string& value);

  /// The underlying YAML node (for writers and dumps).
  const YAML::Node& yaml() const { return node_; }

  /// The same map with `keys` hidden: has(), operator[], keys() and checkKeys() no longer
  /// see them (the registry hands a plugin its node without the `type` that chose it).
  ConfigNode without(std::vector<std::string> keys) const;

 private:
  ConfigNode child(YAML::Node node, std::string childPath) const;

  YAML::Node node_;
  std::shared_ptr<const std::string> file_;
  std::string path_;
  // Where the parent is, for messages about a missing key.
  std::string parentLocation_;
  // Keys of this map that are hidden (without()).
  std::shared_ptr<const std::vector<std::string>> hidden_;
  bool hides(const std::string& key) const;
};

}  // namespace mrqp
