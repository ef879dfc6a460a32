#pragma once
/// @file
/// Documentation generated from the schemas, so that it cannot drift from the code: the JSON
/// Schema of a scenario file (`mrqp schema`), and the key tables of the docs, written
/// between markers in the markdown files:
///
///     <!-- generated: scenario.robot -->
///     ... (rewritten by `mrqp schema --docs docs --write`)
///     <!-- end generated -->
///
/// Block names: `scenario` (the top-level keys), `scenario.<section>[.<section>...]` (a
/// section's keys), `<kind>: <type>` (a plugin type's keys, e.g. `task: com`, `object kind:
/// box`), `plugins` (every plugin type, by kind).

#include <string>

#include "mrqp/plugin/registry.hpp"

namespace mrqp {

/// The JSON Schema (draft 2020-12) of a scenario file, with every plugin type `registry`
/// knows under $defs; pretty-printed, ends with a newline.
std::string scenarioJsonSchema(const PluginRegistry& registry);

/// The markdown of generated block `name` (see the file comment); throws Error for a name
/// that is neither a section of the scenario schema nor a registered plugin type.
std::string generatedBlock(const std::string& name, const PluginRegistry& registry);

/// `text` with every generated block rewritten; throws Error naming `file` and the line of a
/// block that is not closed or has an unknown name.
std::string updateGeneratedBlocks(const std::string& text, const std::string& file,
                                  const PluginRegistry& registry);

}  // namespace mrqp
