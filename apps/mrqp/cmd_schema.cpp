// `mrqp schema`: the JSON Schema of a scenario file (every section, every plugin type under
// $defs), one generated key table, or the docs' generated key tables checked or rewritten.
// Exit 0; 1 when --check finds tables that drifted; 2 on bad input.

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "command.hpp"
#include "mrqp/error.hpp"
#include "mrqp/run/schema_docs.hpp"

namespace fs = std::filesystem;

namespace mrqp::app {
namespace {

struct SchemaOptions {
  std::vector<std::string> pluginPaths;
  std::string out, markdown, docs;
  bool check = false, write = false;
};

std::string readText(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw DataError(fmt::format("{}: cannot read the file", file.string()));
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeText(const fs::path& file, const std::string& text) {
  std::ofstream out(file);
  if (!out || !(out << text))
    throw DataError(fmt::format("{}: cannot write the file", file.string()));
}

// Every markdown file of `dir` with generated blocks, checked (or rewritten).
int docs(const SchemaOptions& o, const PluginRegistry& registry) {
  if (!fs::is_directory(o.docs)) throw DataError(fmt::format("{}: not a folder", o.docs));
  int drifted = 0;
  for (const auto& entry : fs::directory_iterator(o.docs)) {
    if (entry.path().extension() != ".md") continue;
    const std::string text = readText(entry.path());
    const std::string updated = updateGeneratedBlocks(text, entry.path().string(), registry);
    if (updated == text) continue;
    if (o.write) {
      writeText(entry.path(), updated);
      std::cout << "rewrote " << entry.path().string() << "\n";
    } else {
      std::cout << entry.path().string() << ": generated tables differ from the schemas\n";
      ++drifted;
    }
  }
  if (drifted)
    std::cout << "run `mrqp schema --docs " << o.docs << " --write` to regenerate them\n";
  return drifted ? kExitFailure : kExitSuccess;
}

int run(const SchemaOptions& o) {
  PluginRegistry registry;
  for (const auto& p : o.pluginPaths) registry.addSearchPath(p);
  registry.loadAll();
  if (!o.docs.empty()) return docs(o, registry);
  const std::string text =
      o.markdown.empty() ? scenarioJsonSchema(registry) : generatedBlock(o.markdown, registry);
  if (o.out.empty())
    std::cout << text;
  else
    writeText(o.out, text);
  return kExitSuccess;
}

void addSchemaCommand(CLI::App& app, Action& action) {
  auto o = std::make_shared<SchemaOptions>();
  CLI::App* cmd = app.add_subcommand(
      "schema",
      "Print the JSON Schema of a scenario file, one generated key table, or check / rewrite "
      "the docs' generated key tables");
  cmd->add_option("--out", o->out, "Write to this file instead of standard output");
  cmd->add_option("--markdown", o->markdown,
                  "One key table: scenario, scenario.<section>, '<kind>: <type>' (e.g. 'task: "
                  "com'), or plugins");
  cmd->add_option("--docs", o->docs, "A docs folder whose generated tables to check or rewrite");
  cmd->add_flag("--check", o->check, "With --docs: exit 1 naming the files that drifted (default)");
  cmd->add_flag("--write", o->write, "With --docs: rewrite the tables");
  cmd->add_option("--plugin-path", o->pluginPaths, "Extra plugin folder (repeatable)");
  cmd->callback([o, &action] { action = [o] { return run(*o); }; });
}

}  // namespace

MRQP_COMMAND(95, addSchemaCommand);

}  // namespace mrqp::app
