#include "mrqp/run/schema_docs.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "mrqp/error.hpp"
#include "mrqp/run/scenario.hpp"

namespace mrqp {
namespace {

using nlohmann::json;

const std::vector<PluginKind> kKinds{PluginKind::Solver,        PluginKind::Task,
                                     PluginKind::Constraint,    PluginKind::MocapSource,
                                     PluginKind::TelemetrySink, PluginKind::EventDetector,
                                     PluginKind::ObjectKind,    PluginKind::Estimator};

std::string defName(const std::string& plugin) {
  std::string out;
  for (char c : plugin) out += c == ' ' ? '_' : c;
  return out;
}

// A YAML default as JSON: numbers, booleans, strings and lists of them.
json yamlToJson(const YAML::Node& n) {
  if (n.IsSequence()) {
    json out = json::array();
    for (const YAML::Node& e : n) out.push_back(yamlToJson(e));
    return out;
  }
  if (!n.IsScalar()) return nullptr;
  const std::string& s = n.Scalar();
  if (s == "true" || s == "false") return s == "true";
  if (s == ".inf" || s == "-.inf") return s;  // JSON has no infinity
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size()) return v;
  } catch (const std::exception&) {
  }
  return s;
}

void addBounds(json& j, const SchemaField& f) {
  const FieldSpec& s = f.spec;
  if (s.min) j[s.exclusiveMin ? "exclusiveMinimum" : "minimum"] = *s.min;
  if (s.max) j[s.exclusiveMax ? "exclusiveMaximum" : "maximum"] = *s.max;
}

json objectJson(const Schema& schema);

json pluginRef(const SchemaField& f) {
  return {{"$ref", "#/$defs/" + defName(f.plugin)}};
}

json valueJson(const SchemaField& f) {
  json j;
  switch (f.kind) {
    case ValueKind::Number:
      j["type"] = "number";
      addBounds(j, f);
      break;
    case ValueKind::Integer:
      j["type"] = "integer";
      addBounds(j, f);
      break;
    case ValueKind::Bool:
      j["type"] = "boolean";
      break;
    case ValueKind::String:
      j["type"] = "string";
      break;
    case ValueKind::Choice:
      j["enum"] = f.choices;
      break;
    case ValueKind::Vector: {
      json item{{"type", "number"}};
      addBounds(item, f);
      j = {{"type", "array"}, {"items", item}};
      if (f.spec.size > 0) j["minItems"] = j["maxItems"] = f.spec.size;
      break;
    }
    case ValueKind::StringList:
      j = {{"type", "array"}, {"items", {{"type", "string"}}}};
      break;
    case ValueKind::NumberMap: {
      json item{{"type", "number"}};
      addBounds(item, f);
      j = {{"type", "object"}, {"additionalProperties", item}};
      break;
    }
    case ValueKind::Section:
      j = objectJson(*f.section);
      break;
    case ValueKind::SectionList:
      j = {{"type", "array"}, {"items", objectJson(*f.section)}};
      break;
    case ValueKind::SectionMap:
      j = {{"type", "object"}, {"additionalProperties", objectJson(*f.section)}};
      break;
    case ValueKind::Plugin:
      j = pluginRef(f);
      break;
    case ValueKind::PluginList:
      j = {{"type", "array"}, {"items", pluginRef(f)}};
      break;
    case ValueKind::PluginMap:
      j = {{"type", "object"}, {"additionalProperties", pluginRef(f)}};
      break;
    case ValueKind::Any:
      break;
  }
  std::string doc = f.spec.doc;
  if (!f.spec.unit.empty()) doc += " (" + f.spec.unit + ")";
  if (!f.spec.defaultText.empty()) doc += "; default: " + f.spec.defaultText;
  if (!doc.empty()) j["description"] = doc;
  if (!f.defaultValue.empty()) j["default"] = yamlToJson(YAML::Load(f.defaultValue));
  return j;
}

json objectJson(const Schema& schema) {
  json props = json::object();
  json required = json::array();
  for (const SchemaField& f : schema.fields()) {
    props[f.key] = valueJson(f);
    if (f.spec.required) required.push_back(f.key);
  }
  json j{{"type", "object"}, {"properties", props}, {"additionalProperties", false}};
  if (!schema.doc().empty()) j["description"] = schema.doc();
  if (!required.empty()) j["required"] = required;
  if (schema.exactlyOne()) {
    json one = json::array();
    for (const SchemaField& f : schema.fields()) one.push_back({{"required", {f.key}}});
    j["oneOf"] = one;
  }
  return j;
}

// One variant of a plugin kind: the type's keys, its discriminator set to its name, and the
// caller's `common` keys (an object's pose).
json typeJson(const RegisteredType& t, const Schema* common) {
  const char* key = discriminatorOf(t.kind);
  json j = t.info.schema ? objectJson(*t.info.schema) : json{{"type", "object"}};
  j["properties"][key] = {{"const", t.info.name}};
  if (common)
    for (const SchemaField& f : common->fields())
      if (f.key != key) j["properties"][f.key] = valueJson(f);
  j["additionalProperties"] = false;
  j["required"].push_back(key);
  j["description"] = t.info.doc;
  return j;
}

// The schema of `path` (a dotted path under the scenario's root); null when there is none.
const Schema* sectionAt(const std::string& path) {
  const Schema* s = &scenarioSchema();
  std::istringstream parts(path);
  std::string part;
  while (std::getline(parts, part, '.')) {
    const SchemaField* f = s->find(part);
    if (!f || !f->section) return nullptr;
    s = f->section.get();
  }
  return s;
}

std::string pluginTables(const PluginRegistry& registry) {
  std::string out;
  for (PluginKind kind : kKinds)
    for (const RegisteredType& t : registry.types()) {
      if (t.kind != kind) continue;
      out += fmt::format("\n### {} `{}`\n\n{}\n\n", toString(kind), t.info.name, t.info.doc);
      out += t.info.schema && !t.info.schema->fields().empty() ? markdownTable(*t.info.schema)
                                                               : std::string("No keys.\n");
    }
  return out;
}

}  // namespace

std::string scenarioJsonSchema(const PluginRegistry& registry) {
  json j = objectJson(scenarioSchema());
  j["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  j["title"] = "mrqp scenario";
  json defs = json::object();
  const Schema* objectCommon = scenarioSchema().find("objects")->section.get();
  for (PluginKind kind : kKinds) {
    json variants = json::array();
    for (const RegisteredType& t : registry.types())
      if (t.kind == kind)
        variants.push_back(typeJson(t, kind == PluginKind::ObjectKind ? objectCommon : nullptr));
    defs[defName(toString(kind))] = {{"oneOf", variants}};
  }
  j["$defs"] = defs;
  return j.dump(2) + "\n";
}

std::string generatedBlock(const std::string& name, const PluginRegistry& registry) {
  if (name == "plugins") return pluginTables(registry);
  if (name == "scenario") return markdownTable(scenarioSchema(), "", false);
  if (name.rfind("scenario.", 0) == 0)
    if (const Schema* s = sectionAt(name.substr(9))) return markdownTable(*s);
  const auto colon = name.find(": ");
  if (colon != std::string::npos)
    for (PluginKind kind : kKinds)
      if (name.substr(0, colon) == toString(kind)) {
        auto schema = registry.schemaOf(kind, name.substr(colon + 2));
        if (schema) return markdownTable(*schema);
      }
  throw Error(fmt::format("no schema for generated block '{}'", name));
}

std::string updateGeneratedBlocks(const std::string& text, const std::string& file,
                                  const PluginRegistry& registry) {
  static const std::string open = "<!-- generated: ", close = "<!-- end generated -->";
  std::istringstream in(text);
  std::string out, line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    out += line + "\n";
    if (line.rfind(open, 0) != 0) continue;
    const std::string name = line.substr(open.size(), line.rfind(" -->") - open.size());
    const int at = number;
    try {
      out += generatedBlock(name, registry);
    } catch (const Error& e) {
      throw Error(fmt::format("{}:{}: {}", file, at, e.what()));
    }
    while (std::getline(in, line) && line != close) ++number;
    if (line != close) throw Error(fmt::format("{}:{}: block '{}' is not closed", file, at, name));
    ++number;
    out += close + "\n";
  }
  return out;
}

}  // namespace mrqp
