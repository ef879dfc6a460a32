// The docs' key tables and the scenario's JSON Schema are generated from the schemas the
// loaders check with: regenerated here, they must equal what is committed (run `mrqp schema
// --docs docs --write` and `mrqp schema --out docs/scenario.schema.json` after changing a key).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "mrqp/error.hpp"
#include "mrqp/run/schema_docs.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

std::string readText(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

PluginRegistry& registry() {
  static PluginRegistry r;
  static const bool loaded = (r.loadAll(), true);
  (void)loaded;
  return r;
}

TEST(GeneratedDocs, KeyTablesMatchTheSchemas) {
  int blocks = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(MRQP_SOURCE_DIR) / "docs")) {
    if (entry.path().extension() != ".md") continue;
    const std::string text = readText(entry.path());
    for (std::size_t at = text.find("<!-- generated: "); at != std::string::npos;
         at = text.find("<!-- generated: ", at + 1))
      ++blocks;
    EXPECT_EQ(updateGeneratedBlocks(text, entry.path().string(), registry()), text)
        << entry.path().string()
        << " drifted from the schemas: run `mrqp schema --docs docs --write`";
  }
  // Every section of a scenario and every plugin type is documented this way.
  EXPECT_GE(blocks, 15);
}

TEST(GeneratedDocs, JsonSchemaMatchesTheCommittedOne) {
  const fs::path file = fs::path(MRQP_SOURCE_DIR) / "docs" / "scenario.schema.json";
  EXPECT_EQ(scenarioJsonSchema(registry()), readText(file))
      << "run `mrqp schema --out docs/scenario.schema.json`";
}

TEST(GeneratedDocs, UnknownAndUnclosedBlocksAreNamed) {
  try {
    updateGeneratedBlocks("a\n<!-- generated: scenario.nothing -->\n<!-- end generated -->\n",
                          "x.md", registry());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "x.md:2: no schema for generated block 'scenario.nothing'");
  }
  try {
    updateGeneratedBlocks("<!-- generated: scenario.sim -->\n| stale |\n", "y.md", registry());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "y.md:1: block 'scenario.sim' is not closed");
  }
}

}  // namespace
}  // namespace mrqp
