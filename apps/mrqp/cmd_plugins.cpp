// `mrqp plugins`: every plugin type on the search path, with its library and parameters.

#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "mrqp/plugin/registry.hpp"

namespace mrqp::app {
namespace {

struct PluginsOptions {
  std::vector<std::string> paths;
  bool json = false;
};

// One key of a type: name, type, unit, then its doc with default and bounds.
void printField(const SchemaField& f) {
  const std::string dflt = f.spec.required               ? " (required)"
                           : !f.spec.defaultText.empty() ? " (default " + f.spec.defaultText + ")"
                           : f.defaultValue.empty()      ? ""
                                                         : " (default " + f.defaultValue + ")";
  const std::string bounds = boundsText(f);
  std::cout << fmt::format("  {:<20}   {:<24} {:<7} {}{}{}{}\n", "", f.key, toString(f.kind),
                           f.spec.doc, f.spec.unit.empty() ? "" : " [" + f.spec.unit + "]",
                           bounds.empty() ? "" : " (" + bounds + ")", dflt);
}

int run(const PluginsOptions& o) {
  PluginRegistry registry;
  for (const auto& p : o.paths) registry.addSearchPath(p);
  // Every library that loads is listed; those that do not are named, and the exit says so.
  registry.loadAll(PluginRegistry::OnFailure::Skip);
  for (const auto& f : registry.loadFailures()) std::cerr << "mrqp plugins: " << f.message << "\n";
  const int status = registry.loadFailures().empty() ? kExitSuccess : kExitBadInput;
  const auto types = registry.types();
  if (o.json) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& t : types) {
      nlohmann::json params = nlohmann::json::array();
      if (t.info.schema)
        for (const SchemaField& f : t.info.schema->fields())
          params.push_back(
              {{"name", f.key},
               {"type", toString(f.kind)},
               {"unit", f.spec.unit},
               {"default", f.spec.defaultText.empty() ? f.defaultValue : f.spec.defaultText},
               {"bounds", boundsText(f)},
               {"required", f.spec.required},
               {"doc", f.spec.doc}});
      j.push_back({{"kind", toString(t.kind)},
                   {"name", t.info.name},
                   {"doc", t.info.doc},
                   {"library", t.library},
                   {"parameters", params}});
    }
    std::cout << nlohmann::json{{"search_path",
                                 [&] {
                                   std::vector<std::string> v;
                                   for (const auto& d : registry.searchPath())
                                     v.push_back(d.string());
                                   return v;
                                 }()},
                                {"types", j}}
                     .dump(2)
              << "\n";
    return status;
  }
  std::cout << "plugin search path:\n";
  for (const auto& d : registry.searchPath()) std::cout << "  " << d.string() << "\n";
  PluginKind last{};
  bool first = true;
  for (const auto& t : types) {
    if (first || t.kind != last) std::cout << fmt::format("\n{} types:\n", toString(t.kind));
    first = false;
    last = t.kind;
    std::cout << fmt::format("  {:<20} {}\n  {:<20} from {}\n", t.info.name, t.info.doc, "",
                             t.library);
    if (t.info.schema)
      for (const SchemaField& f : t.info.schema->fields()) printField(f);
  }
  if (types.empty()) std::cout << "\nno plugin types found\n";
  return status;
}

}  // namespace

namespace {

void addPluginsCommand(CLI::App& app, Action& action) {
  auto o = std::make_shared<PluginsOptions>();
  CLI::App* cmd = app.add_subcommand("plugins",
                                     "List every plugin type (solvers, tasks, constraints, "
                                     "mocap sources, ...) with its library and parameters");
  cmd->add_option("--plugin-path", o->paths, "Extra folder to search (repeatable)");
  cmd->add_flag("--json", o->json, "Print JSON instead of text");
  cmd->callback([o, &action] { action = [o] { return run(*o); }; });
}

}  // namespace

MRQP_COMMAND(90, addPluginsCommand);

}  // namespace mrqp::app
