#pragma once
/// @file
/// One schema per configurable thing (a plugin type, a scenario section): its keys with
/// type, unit, default, bounds and a line of doc. The same declaration checks a YAML node
/// (unknown keys, types, bounds), reads it into a C++ struct (Binding), is printed by
/// `mrqp plugins`, and generates the docs' key tables and the JSON Schema of `mrqp schema`,
/// so that the docs cannot drift from the code (in the spirit of mc_rtc's Schema).

#include <fmt/format.h>

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "mrqp/config/config.hpp"

namespace mrqp {

class Schema;

/// What a key's value is.
enum class ValueKind {
  Number,       ///< A real number (bounds apply).
  Integer,      ///< A whole number (bounds apply).
  Bool,         ///< true or false.
  String,       ///< Any string (`format` says what it names: an entity, a surface, a path...).
  Choice,       ///< One of `choices`.
  Vector,       ///< A list of `size` numbers (0: any length); bounds apply to each element.
  StringList,   ///< A list of strings.
  NumberMap,    ///< A map of name -> number (bounds apply to each value).
  Section,      ///< A map checked by `section`.
  SectionList,  ///< A list of maps, each checked by `section`.
  SectionMap,   ///< A map of name -> map, each checked by `section`.
  Plugin,       ///< A map naming a registered type of plugin kind `plugin` by `discriminator`.
  PluginList,   ///< A list of such maps.
  PluginMap,    ///< A map of name -> such map (scenario objects by `kind`).
  Any,          ///< Anything (checked elsewhere, e.g. a choice or a map written inline).
};
/// "number", "section", ... as printed in docs.
const char* toString(ValueKind kind);

/// How a field is declared (designated initializers, in this order:
/// `{.doc = "...", .unit = "m", .min = 0, .exclusiveMin = true}`).
struct FieldSpec {
  std::string doc;                 ///< One line: what the value means.
  std::string unit;                ///< SI unit ("m", "N m/rad", "s"); empty: none.
  std::optional<double> min, max;  ///< Bounds of numbers (and of each vector element).
  bool exclusiveMin = false;       ///< `min` itself is not allowed (a positive number).
  bool exclusiveMax = false;       ///< `max` itself is not allowed.
  bool required = false;           ///< The key must be present (it then has no default).
  std::string format;              ///< What a string names: entity, surface, frame, joint, path.
  int size = 0;                    ///< Vectors: the number of elements (0: any).
  /// The default as shown in docs when the struct's own default does not say it (e.g.
  /// "the type name", "current pose"); empty: the struct's value.
  std::string defaultText;
  /// What a bad value is told it should be ("6 non-negative weights [x, y, z, rx, ry, rz]"),
  /// instead of the generic words; empty: the generic ones.
  std::string expected;
};

/// A FieldSpec for a positive number (> 0), documented by `doc` in `unit`.
FieldSpec positive(std::string doc, std::string unit = "");
/// The same for a non-negative number (>= 0).
FieldSpec nonNegative(std::string doc, std::string unit = "");

/// One key of a schema.
struct SchemaField {
  std::string key;
  ValueKind kind = ValueKind::Number;
  FieldSpec spec;
  std::string defaultValue;               ///< YAML text of the default; empty when none.
  std::vector<std::string> choices;       ///< Choice: the accepted words.
  std::shared_ptr<const Schema> section;  ///< Section, SectionList, SectionMap.
  std::string plugin;                     ///< Plugin kinds: "task", "solver", "object", ...
  std::string discriminator = "type";     ///< Plugin kinds: the key naming the type.
};

/// The keys a configurable thing accepts. Immutable once built; shared by pointer.
class Schema {
 public:
  Schema(std::string name, std::string doc) : name_(std::move(name)), doc_(std::move(doc)) {}

  const std::string& name() const { return name_; }
  const std::string& doc() const { return doc_; }
  const std::vector<SchemaField>& fields() const { return fields_; }
  const SchemaField* find(std::string_view key) const;
  /// Adds a field; throws Error when the key is already declared.
  void add(SchemaField field);
  /// Whether exactly one of the fields must be present (a goal is one of reach, on, ...).
  bool exactlyOne() const { return exactlyOne_; }
  void setExactlyOne(bool on) { exactlyOne_ = on; }
  /// Keys this schema also accepts without declaring them (a plugin type's `type`, checked
  /// by the registry; an object's common keys, declared by the scenario's object schema).
  const std::vector<std::string>& extraKeys() const { return extraKeys_; }
  void allowKey(std::string key) { extraKeys_.push_back(std::move(key)); }

  /// Checks `node` (a map, or absent/null): unknown keys (the error lists the accepted
  /// ones), missing required keys, value types, bounds and choices, recursively into
  /// sections. Plugin-typed fields are left to the registry that creates them. Throws
  /// ConfigError naming the file, line, column and key path.
  void validate(const ConfigNode& node) const;
  /// Checks one value against `field` (what validate() does for each key).
  static void validateValue(const ConfigNode& value, const SchemaField& field);

 private:
  std::string name_, doc_;
  std::vector<SchemaField> fields_;
  std::vector<std::string> extraKeys_;
  bool exactlyOne_ = false;
};

/// Reads a YAML node into a struct T through a schema built together with the readers: the
/// defaults shown by the schema are T{}'s own, so code, checks and docs say the same.
///
/// @code
///   static const Binding<ComOptions> b = Binding<ComOptions>("com", "the CoM task")
///       .field("weight", &ComOptions::weight, {.doc = "task weight", .min = 0})
///       .field("filter_time", &ComOptions::filterTime, {.doc = "...", .unit = "s", .min = 0});
///   ComOptions o = b.load(node["com"]);
/// @endcode
template <class T>
class Binding {
 public:
  Binding(std::string name, std::string doc)
      : schema_(std::make_shared<Schema>(std::move(name), std::move(doc))) {}

  /// A number, integer, bool or string member.
  template <class V>
  Binding& field(std::string key, V T::*member, FieldSpec spec);
  /// An optional number (absent: std::nullopt).
  Binding& field(std::string key, std::optional<double> T::*member, FieldSpec spec);
  /// A fixed-size vector (Eigen::Vector2d, 3d, 6d...) or a VectorXd of spec.size elements.
  template <int N>
  Binding& field(std::string key, Eigen::Matrix<double, N, 1> T::*member, FieldSpec spec);
  /// A list of strings.
  Binding& field(std::string key, std::vector<std::string> T::*member, FieldSpec spec);
  /// A map of name -> number.
  Binding& field(std::string key, std::map<std::string, double> T::*member, FieldSpec spec);
  /// An enumeration written as one of `words`.
  template <class E>
  Binding& choice(std::string key, E T::*member, std::vector<std::pair<std::string, E>> words,
                  FieldSpec spec);
  /// A member of a base struct of T (a config extending a library's parameter struct).
  template <class V, class B>
  requires(std::is_base_of_v<B, T> &&
           !std::is_same_v<B, T>) Binding& field(std::string key, V B::*member, FieldSpec spec) {
    return field(std::move(key), static_cast<V T::*>(member), std::move(spec));
  }
  /// The same for choice().
  template <class E, class B>
  requires(std::is_base_of_v<B, T> && !std::is_same_v<B, T>) Binding& choice(
      std::string key, E B::*member, std::vector<std::pair<std::string, E>> words, FieldSpec spec) {
    return choice(std::move(key), static_cast<E T::*>(member), std::move(words), std::move(spec));
  }
  /// A nested section read by `sub` into a member struct.
  template <class U>
  Binding& section(std::string key, U T::*member, const Binding<U>& sub, FieldSpec spec);
  /// A nested section whose keys `sub` reads into this same struct (`camera: {eye, target}`
  /// into the snapshot settings' own members).
  Binding& inlineSection(std::string key, const Binding<T>& sub, FieldSpec spec);
  /// A key that is checked and documented here but read by someone else (a plugin section
  /// the registry creates, a list of them).
  Binding& declare(SchemaField meta) {
    return add(std::move(meta), [](const ConfigNode&, T&) {});
  }
  /// Anything else: `meta` describes it (docs, checks), `read` assigns it.
  Binding& custom(SchemaField meta, std::function<void(const ConfigNode&, T&)> read);

  const std::shared_ptr<const Schema> schema() const { return schema_; }
  /// Checks `node` and assigns the keys it has to `out` (absent keys keep out's values).
  void read(const ConfigNode& node, T& out) const;
  /// T{} with the keys of `node` read into it.
  T load(const ConfigNode& node) const {
    T out{};
    read(node, out);
    return out;
  }

 private:
  Binding& add(SchemaField meta, std::function<void(const ConfigNode&, T&)> read) {
    schema_->add(std::move(meta));
    readers_.emplace_back(schema_->fields().back().key, std::move(read));
    return *this;
  }

  std::shared_ptr<Schema> schema_;
  std::vector<std::pair<std::string, std::function<void(const ConfigNode&, T&)>>> readers_;
};

/// A key holding a plugin type's section (`solver: {type: ...}`, kind Plugin), a list of
/// them (`tasks:`, PluginList) or a map of them (`objects:`, PluginMap), of plugin kind
/// `plugin` ("solver", "task", "object kind", ...) named by `discriminator`.
SchemaField pluginField(std::string key, ValueKind kind, std::string plugin, FieldSpec spec,
                        std::string discriminator = "type");
/// A key whose value is checked by its reader only (kind Any), documented by `spec`.
SchemaField anyField(std::string key, FieldSpec spec);
/// A section, a list of sections or a map of them (kind Section, SectionList, SectionMap)
/// checked by `section`.
SchemaField sectionField(std::string key, ValueKind kind, std::shared_ptr<const Schema> section,
                         FieldSpec spec);

/// YAML text of a default value, for docs and JSON Schema.
std::string defaultText(double v);
std::string defaultText(int v);
std::string defaultText(bool v);
std::string defaultText(const std::string& v);
std::string defaultText(const Eigen::VectorXd& v);
std::string defaultText(const std::vector<std::string>& v);

/// A markdown table of `schema`'s keys (key, type, unit, default, bounds, description);
/// with `nested`, the nested sections follow as their own tables, their keys prefixed by
/// `prefix` + the section's key (e.g. "approach."). Plugin fields name their kind.
std::string markdownTable(const Schema& schema, const std::string& prefix = "", bool nested = true);
/// The bounds of a field as text ("> 0", ">= 0", "[0, 1]"), empty when none.
std::string boundsText(const SchemaField& field);

// --- Binding implementation --------------------------------------------------------------

namespace detail {
template <class V>
constexpr ValueKind scalarKind() {
  if constexpr (std::is_same_v<V, double>)
    return ValueKind::Number;
  else if constexpr (std::is_same_v<V, int>)
    return ValueKind::Integer;
  else if constexpr (std::is_same_v<V, bool>)
    return ValueKind::Bool;
  else {
    static_assert(std::is_same_v<V, std::string>, "field(): unsupported member type");
    return ValueKind::String;
  }
}
inline SchemaField makeField(std::string key, ValueKind kind, FieldSpec spec, std::string dflt) {
  SchemaField f;
  f.key = std::move(key);
  f.kind = kind;
  f.defaultValue = spec.required ? std::string() : std::move(dflt);
  f.spec = std::move(spec);
  return f;
}
}  // namespace detail

template <class T>
template <class V>
Binding<T>& Binding<T>::field(std::string key, V T::*member, FieldSpec spec) {
  constexpr ValueKind kind = detail::scalarKind<V>();
  SchemaField f =
      detail::makeField(std::move(key), kind, std::move(spec), defaultText(T{}.*member));
  return add(std::move(f), [member](const ConfigNode& n, T& out) { out.*member = n.as<V>(); });
}

template <class T>
Binding<T>& Binding<T>::field(std::string key, std::optional<double> T::*member, FieldSpec spec) {
  const std::optional<double> d = T{}.*member;
  SchemaField f = detail::makeField(std::move(key), ValueKind::Number, std::move(spec),
                                    d ? defaultText(*d) : "");
  return add(std::move(f), [member](const ConfigNode& n, T& out) { out.*member = n.as<double>(); });
}

template <class T>
template <int N>
Binding<T>& Binding<T>::field(std::string key, Eigen::Matrix<double, N, 1> T::*member,
                              FieldSpec spec) {
  if constexpr (N > 0) spec.size = N;
  const Eigen::VectorXd d = T{}.*member;
  SchemaField f =
      detail::makeField(std::move(key), ValueKind::Vector, std::move(spec), defaultText(d));
  return add(std::move(f),
             [member](const ConfigNode& n, T& out) { out.*member = n.as<Eigen::VectorXd>(); });
}

template <class T>
Binding<T>& Binding<T>::field(std::string key, std::vector<std::string> T::*member,
                              FieldSpec spec) {
  SchemaField f = detail::makeField(std::move(key), ValueKind::StringList, std::move(spec),
                                    defaultText(T{}.*member));
  return add(std::move(f), [member](const ConfigNode& n, T& out) {
    out.*member = n.as<std::vector<std::string>>();
  });
}

template <class T>
Binding<T>& Binding<T>::field(std::string key, std::map<std::string, double> T::*member,
                              FieldSpec spec) {
  SchemaField f = detail::makeField(std::move(key), ValueKind::NumberMap, std::move(spec), "{}");
  return add(std::move(f), [member](const ConfigNode& n, T& out) {
    for (const std::string& k : n.keys()) (out.*member)[k] = n[k].as<double>();
  });
}

template <class T>
template <class E>
Binding<T>& Binding<T>::choice(std::string key, E T::*member,
                               std::vector<std::pair<std::string, E>> words, FieldSpec spec) {
  std::string dflt;
  const E d = T{}.*member;
  for (const auto& [w, e] : words)
    if (e == d) dflt = w;
  SchemaField f = detail::makeField(std::move(key), ValueKind::Choice, std::move(spec), dflt);
  for (const auto& w : words) f.choices.push_back(w.first);
  return add(std::move(f), [member, words](const ConfigNode& n, T& out) {
    const std::string v = n.as<std::string>();
    for (const auto& [w, e] : words)
      if (w == v) out.*member = e;
  });
}

template <class T>
template <class U>
Binding<T>& Binding<T>::section(std::string key, U T::*member, const Binding<U>& sub,
                                FieldSpec spec) {
  SchemaField f = detail::makeField(std::move(key), ValueKind::Section, std::move(spec), "");
  f.section = sub.schema();
  return add(std::move(f),
             [member, sub](const ConfigNode& n, T& out) { sub.read(n, out.*member); });
}

template <class T>
Binding<T>& Binding<T>::inlineSection(std::string key, const Binding<T>& sub, FieldSpec spec) {
  SchemaField f = detail::makeField(std::move(key), ValueKind::Section, std::move(spec), "");
  f.section = sub.schema();
  return add(std::move(f), [sub](const ConfigNode& n, T& out) { sub.read(n, out); });
}

template <class T>
Binding<T>& Binding<T>::custom(SchemaField meta, std::function<void(const ConfigNode&, T&)> read) {
  return add(std::move(meta), std::move(read));
}

template <class T>
void Binding<T>::read(const ConfigNode& node, T& out) const {
  schema_->validate(node);
  for (const auto& [key, reader] : readers_) {
    const ConfigNode v = node[key];
    if (v.isDefined() && !v.isNull()) reader(v, out);
  }
}

}  // namespace mrqp
