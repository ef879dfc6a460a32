#include "mrqp/config/schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "mrqp/error.hpp"

namespace mrqp {
namespace {

std::string number(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  return fmt::format("{}", v);
}

// The expectation a bound puts into words, for errors and docs.
std::string expectation(const SchemaField& f) {
  const FieldSpec& s = f.spec;
  const bool integer = f.kind == ValueKind::Integer;
  const char* noun = integer ? "integer" : "number";
  const char* what = integer ? "an integer" : "a number";
  if (s.min && *s.min == 0 && !s.max)
    return fmt::format("expected a {} {}", s.exclusiveMin ? "positive" : "non-negative", noun);
  if (s.min && s.max)
    return fmt::format("expected {} in {}{}, {}{}", what, s.exclusiveMin ? "(" : "[",
                       number(*s.min), number(*s.max), s.exclusiveMax ? ")" : "]");
  if (s.min)
    return fmt::format("expected {} {} {}", what, s.exclusiveMin ? ">" : ">=", number(*s.min));
  if (s.max)
    return fmt::format("expected {} {} {}", what, s.exclusiveMax ? "<" : "<=", number(*s.max));
  return fmt::format("expected {}", what);
}

bool inBounds(const SchemaField& f, double v) {
  const FieldSpec& s = f.spec;
  if (s.min && (s.exclusiveMin ? !(v > *s.min) : !(v >= *s.min))) return false;
  if (s.max && (s.exclusiveMax ? !(v < *s.max) : !(v <= *s.max))) return false;
  return true;
}

void checkNumber(const ConfigNode& n, const SchemaField& f) {
  const double v = f.kind == ValueKind::Integer ? n.as<int>() : n.as<double>();
  if (inBounds(f, v)) return;
  if (!f.spec.expected.empty()) n.fail("expected " + f.spec.expected);
  n.fail(fmt::format("{}, got {}", expectation(f), number(v)));
}

void checkChoice(const ConfigNode& n, const SchemaField& f) {
  const std::string v = n.as<std::string>();
  if (std::find(f.choices.begin(), f.choices.end(), v) != f.choices.end()) return;
  n.fail(fmt::format("expected one of {}, got '{}'", fmt::join(f.choices, ", "), v));
}

void checkVector(const ConfigNode& n, const SchemaField& f) {
  const std::string& expected = f.spec.expected;
  if (!expected.empty() && !n.isSequence()) n.fail("expected " + expected);
  const std::vector<double> v = n.as<std::vector<double>>();
  if (f.spec.size > 0 && static_cast<int>(v.size()) != f.spec.size)
    n.fail(expected.empty()
               ? fmt::format("expected a list of {} numbers, got {}", f.spec.size, v.size())
               : "expected " + expected);
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (inBounds(f, v[i])) continue;
    if (!expected.empty()) n.fail("expected " + expected);
    n[i].fail(fmt::format("{}, got {}", expectation(f), number(v[i])));
  }
}

void requireMap(const ConfigNode& n, const char* what) {
  if (!n.isMap()) n.fail(fmt::format("expected {}", what));
}

}  // namespace

const char* toString(ValueKind kind) {
  switch (kind) {
    case ValueKind::Number:
      return "number";
    case ValueKind::Integer:
      return "integer";
    case ValueKind::Bool:
      return "bool";
    case ValueKind::String:
      return "string";
    case ValueKind::Choice:
      return "choice";
    case ValueKind::Vector:
      return "vector";
    case ValueKind::StringList:
      return "list of strings";
    case ValueKind::NumberMap:
      return "map name -> number";
    case ValueKind::Section:
      return "section";
    case ValueKind::SectionList:
      return "list of sections";
    case ValueKind::SectionMap:
      return "map name -> section";
    case ValueKind::Plugin:
      return "plugin";
    case ValueKind::PluginList:
      return "list of plugins";
    case ValueKind::PluginMap:
      return "map name -> plugin";
    case ValueKind::Any:
      return "any";
  }
  return "?";
}

const SchemaField* Schema::find(std::string_view key) const {
  for (const SchemaField& f : fields_)
    if (f.key == key) return &f;
  return nullptr;
}

void Schema::add(SchemaField field) {
  if (find(field.key))
    throw Error(fmt::format("schema '{}': key '{}' declared twice", name_, field.key));
  fields_.push_back(std::move(field));
}

void Schema::validateValue(const ConfigNode& v, const SchemaField& f) {
  switch (f.kind) {
    case ValueKind::Number:
    case ValueKind::Integer:
      checkNumber(v, f);
      break;
    case ValueKind::Bool:
      v.as<bool>();
      break;
    case ValueKind::String:
      v.as<std::string>();
      break;
    case ValueKind::Choice:
      checkChoice(v, f);
      break;
    case ValueKind::Vector:
      checkVector(v, f);
      break;
    case ValueKind::StringList:
      v.as<std::vector<std::string>>();
      break;
    case ValueKind::NumberMap:
      requireMap(v, "a map of name -> number");
      for (const std::string& k : v.keys()) checkNumber(v[k], f);
      break;
    case ValueKind::Section:
      f.section->validate(v);
      break;
    case ValueKind::SectionList:
      for (const ConfigNode& e : v.elements()) f.section->validate(e);
      break;
    case ValueKind::SectionMap:
      requireMap(v, "a map of name -> section");
      for (const std::string& k : v.keys()) f.section->validate(v[k]);
      break;
    case ValueKind::PluginList:
      v.elements();
      break;  // each checked by the registry
    case ValueKind::PluginMap:
      requireMap(v, "a map of name -> parameters");
      break;
    case ValueKind::Plugin:
    case ValueKind::Any:
      break;
  }
}

void Schema::validate(const ConfigNode& node) const {
  if (!node.isDefined() || node.isNull()) {
    for (const SchemaField& f : fields_)
      if (f.spec.required) node.required(f.key);
    return;
  }
  std::vector<std::string> allowed;
  for (const SchemaField& f : fields_) allowed.push_back(f.key);
  allowed.insert(allowed.end(), extraKeys_.begin(), extraKeys_.end());
  node.checkKeys(allowed);
  int present = 0;
  for (const SchemaField& f : fields_) {
    const ConfigNode v = node[f.key];
    if (!v.isDefined() || v.isNull()) {
      if (f.spec.required) node.required(f.key);
      continue;
    }
    ++present;
    validateValue(v, f);
  }
  if (exactlyOne_ && present != 1) {
    std::vector<std::string> keys;
    for (const SchemaField& f : fields_) keys.push_back(f.key);
    node.fail(fmt::format("expected exactly one of {}", fmt::join(keys, ", ")));
  }
}

FieldSpec positive(std::string doc, std::string unit) {
  return {.doc = std::move(doc), .unit = std::move(unit), .min = 0.0, .exclusiveMin = true};
}

FieldSpec nonNegative(std::string doc, std::string unit) {
  return {.doc = std::move(doc), .unit = std::move(unit), .min = 0.0};
}

SchemaField pluginField(std::string key, ValueKind kind, std::string plugin, FieldSpec spec,
                        std::string discriminator) {
  SchemaField f;
  f.key = std::move(key);
  f.kind = kind;
  f.plugin = std::move(plugin);
  f.discriminator = std::move(discriminator);
  f.spec = std::move(spec);
  return f;
}

SchemaField anyField(std::string key, FieldSpec spec) {
  SchemaField f;
  f.key = std::move(key);
  f.kind = ValueKind::Any;
  f.spec = std::move(spec);
  return f;
}

SchemaField sectionField(std::string key, ValueKind kind, std::shared_ptr<const Schema> section,
                         FieldSpec spec) {
  SchemaField f;
  f.key = std::move(key);
  f.kind = kind;
  f.section = std::move(section);
  f.spec = std::move(spec);
  return f;
}

std::string defaultText(double v) {
  return number(v);
}
std::string defaultText(int v) {
  return std::to_string(v);
}
std::string defaultText(bool v) {
  return v ? "true" : "false";
}
std::string defaultText(const std::string& v) {
  return v.empty() ? std::string() : v;
}
std::string defaultText(const Eigen::VectorXd& v) {
  std::vector<std::string> parts;
  for (Eigen::Index i = 0; i < v.size(); ++i) parts.push_back(number(v[i]));
  return fmt::format("[{}]", fmt::join(parts, ", "));
}
std::string defaultText(const std::vector<std::string>& v) {
  return fmt::format("[{}]", fmt::join(v, ", "));
}

std::string boundsText(const SchemaField& f) {
  if (f.kind != ValueKind::Number && f.kind != ValueKind::Integer && f.kind != ValueKind::Vector &&
      f.kind != ValueKind::NumberMap)
    return {};
  const FieldSpec& s = f.spec;
  if (s.min && s.max)
    return fmt::format("{}{}, {}{}", s.exclusiveMin ? "(" : "[", number(*s.min), number(*s.max),
                       s.exclusiveMax ? ")" : "]");
  if (s.min) return fmt::format("{} {}", s.exclusiveMin ? ">" : ">=", number(*s.min));
  if (s.max) return fmt::format("{} {}", s.exclusiveMax ? "<" : "<=", number(*s.max));
  return {};
}

namespace {

std::string typeText(const SchemaField& f) {
  switch (f.kind) {
    case ValueKind::Choice:
      return fmt::format("one of {}", fmt::join(f.choices, ", "));
    case ValueKind::Vector:
      return f.spec.size > 0 ? fmt::format("{} numbers", f.spec.size) : "list of numbers";
    case ValueKind::String:
      return f.spec.format.empty() ? "string" : f.spec.format;
    case ValueKind::Section:
      return "section (below)";
    case ValueKind::SectionList:
      return "list of sections (below)";
    case ValueKind::SectionMap:
      return "map name -> section (below)";
    case ValueKind::Plugin:
      return fmt::format("{} (by `{}`)", f.plugin, f.discriminator);
    case ValueKind::PluginList:
      return fmt::format("list of {} (by `{}`)", f.plugin, f.discriminator);
    case ValueKind::PluginMap:
      return fmt::format("map name -> {} (by `{}`)", f.plugin, f.discriminator);
    default:
      return toString(f.kind);
  }
}

std::string cell(std::string s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace

std::string markdownTable(const Schema& schema, const std::string& prefix, bool nested) {
  std::string out =
      "| key | type | unit | default | bounds | description |\n|---|---|---|---|---|---|\n";
  std::vector<const SchemaField*> sections;
  for (const SchemaField& f : schema.fields()) {
    const std::string dflt = f.spec.required               ? "required"
                             : !f.spec.defaultText.empty() ? f.spec.defaultText
                             : f.defaultValue.empty()      ? "—"
                                                           : "`" + f.defaultValue + "`";
    out += fmt::format("| `{}{}` | {} | {} | {} | {} | {} |\n", prefix, f.key, cell(typeText(f)),
                       f.spec.unit.empty() ? "" : f.spec.unit, cell(dflt), cell(boundsText(f)),
                       cell(f.spec.doc));
    if (f.section && nested) sections.push_back(&f);
  }
  if (schema.exactlyOne()) out += fmt::format("\nExactly one of the keys above is given.\n");
  for (const SchemaField* f : sections) {
    const std::string sub = prefix + f->key +
                            (f->kind == ValueKind::SectionList  ? "[]."
                             : f->kind == ValueKind::SectionMap ? ".<name>."
                                                                : ".");
    out += fmt::format("\n`{}`: {}\n\n", prefix + f->key, f->section->doc());
    out += markdownTable(*f->section, sub);
  }
  return out;
}

}  // namespace mrqp
