// The plugin registry: search path, loading errors (exact messages), type lookup from YAML.

#include <gtest/gtest.h>

#include <filesystem>

#include "mrqp/error.hpp"
#include "mrqp/plugin/registry.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

const fs::path kDir = TEST_PLUGIN_DIR;

std::string abs(const fs::path& p) {
  return fs::absolute(p).lexically_normal().string();
}

template <class Fn>
std::string errorOf(Fn fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Plugins, LibraryNotFoundListsThePathsSearched) {
  PluginRegistry r;
  r.setSearchPath({kDir / "good", kDir / "dup"});
  EXPECT_EQ(errorOf([&] { r.load("nope"); }),
            "plugin 'nope': no libmrqp_plugin_nope.so in the plugin search path (searched: " +
                (kDir / "good").string() + ", " + (kDir / "dup").string() +
                "); add its folder to MRQP_PLUGIN_PATH or to plugin_paths: in the configuration");
}

TEST(Plugins, NotAPluginIsRejectedByName) {
  PluginRegistry r;
  const fs::path lib = kDir / "notplugin/libmrqp_plugin_test_notplugin.so";
  EXPECT_EQ(errorOf([&] { r.load(lib.string()); }),
            "plugin library " + abs(lib) +
                ": not an mrqp plugin (it does not export 'mrqp_plugin_entry'; define it with "
                "MRQP_PLUGIN(...) from <mrqp/plugin/plugin.hpp>)");
  // Found by scanning too: a file named like a plugin must be one.
  r.setSearchPath({kDir / "notplugin"});
  EXPECT_THROW(r.loadAll(), PluginError);
}

TEST(Plugins, AbiMismatchNamesBothVersions) {
  PluginRegistry r;
  r.setSearchPath({kDir / "abi"});
  const fs::path lib = kDir / "abi/libmrqp_plugin_test_abi.so";
  EXPECT_EQ(errorOf([&] { r.load("test_abi"); }),
            "plugin library " + abs(lib) + ": plugin 'test_abi' was built for plugin ABI version " +
                std::to_string(kPluginAbiVersion + 998) + ", but this mrqp uses ABI version " +
                std::to_string(kPluginAbiVersion) + "; rebuild the plugin against this mrqp");
}

TEST(Plugins, DuplicateTypeNameNamesBothFiles) {
  PluginRegistry r;
  r.setSearchPath({kDir / "good", kDir / "dup"});
  EXPECT_EQ(errorOf([&] { r.loadAll(); }), "solver type 'test-echo' is registered twice: by " +
                                               abs(kDir / "good/libmrqp_plugin_test_good.so") +
                                               " and by " +
                                               abs(kDir / "dup/libmrqp_plugin_test_dup.so"));
}

class LoadedRegistry : public ::testing::Test {
 protected:
  void SetUp() override {
    registry_.setSearchPath({kDir / "good"});
    registry_.loadAll();
  }
  PluginRegistry registry_;
};

TEST_F(LoadedRegistry, CreatesATypeByNameWithItsParameters) {
  auto solver =
      registry_.createSolver(ConfigNode::loadString("type: test-echo\nscale: 2\n", "cfg.yaml"));
  ASSERT_TRUE(solver);
  EXPECT_EQ(solver->typeName(), "test-echo");
  QpProblem qp;
  qp.resize(2, 0, 0);
  qp.H.setIdentity();
  qp.g << 1, -1;
  QpSolution s;
  solver->solve(qp, s);
  EXPECT_DOUBLE_EQ(s.x[0], -2.0);
  const auto types = registry_.types();
  ASSERT_EQ(types.size(), 1u);
  EXPECT_EQ(types[0].library, abs(kDir / "good/libmrqp_plugin_test_good.so"));
}

TEST_F(LoadedRegistry, UnknownTypeListsTheKnownOnes) {
  EXPECT_EQ(
      errorOf(
          [&] { registry_.createSolver(ConfigNode::loadString("type: tset-echo\n", "cfg.yaml")); }),
      "cfg.yaml:1:7: type: unknown solver type 'tset-echo' (known solver types: test-echo); a "
      "plugin outside the build and install folders is found through MRQP_PLUGIN_PATH or "
      "plugin_paths: in the scenario");
}

TEST_F(LoadedRegistry, UnknownParameterIsAnErrorWithItsLine) {
  EXPECT_EQ(
      errorOf([&] {
        registry_.createSolver(ConfigNode::loadString("type: test-echo\nsclae: 2\n", "cfg.yaml"));
      }),
      "cfg.yaml:2:1: sclae: unknown key 'sclae' (expected one of: type, scale)");
}

TEST_F(LoadedRegistry, BadParameterValueNamesFileLineAndKey) {
  EXPECT_EQ(errorOf([&] {
              registry_.createSolver(
                  ConfigNode::loadString("type: test-echo\nscale: fast\n", "cfg.yaml"));
            }),
            "cfg.yaml:2:8: scale: expected a number, got 'fast'");
}

TEST_F(LoadedRegistry, MissingTypeKeyIsAnError) {
  EXPECT_EQ(
      errorOf([&] { registry_.createSolver(ConfigNode::loadString("scale: 2\n", "cfg.yaml")); }),
      "cfg.yaml:1:1: type: missing required key");
}

TEST(Plugins, DefaultSearchPathFindsTheBuiltInSolvers) {
  PluginRegistry r;
  r.loadAll();
  const auto names = r.typeNames(PluginKind::Solver);
  EXPECT_NE(std::find(names.begin(), names.end(), "dense-active-set"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "sparse"), names.end());
}

TEST(Plugins, MrqpPluginPathIsSearched) {
  ::setenv("MRQP_PLUGIN_PATH", (kDir / "good").c_str(), 1);
  const auto path = PluginRegistry::defaultSearchPath();
  ::unsetenv("MRQP_PLUGIN_PATH");
  EXPECT_NE(std::find(path.begin(), path.end(), (kDir / "good").lexically_normal()), path.end());
}

}  // namespace
}  // namespace mrqp
