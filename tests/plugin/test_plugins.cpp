// The plugin registry: search path, loading errors (exact messages), type lookup from YAML.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "mrqp/error.hpp"
#include "mrqp/plugin/build_facts.hpp"
#include "mrqp/plugin/registry.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

const fs::path kDir = TEST_PLUGIN_DIR;

std::string abs(const fs::path& p) {
  return fs::absolute(p).lexically_normal().string();
}

// Whether the registry holds a type of that name.
bool hasType(const PluginRegistry& r, const std::string& name) {
  for (const RegisteredType& t : r.types())
    if (t.info.name == name) return true;
  return false;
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

TEST(Plugins, DifferentEigenAlignmentIsRefusedNamingWhatDiffers) {
  PluginRegistry r;
  r.setSearchPath({kDir / "layout"});
  const fs::path lib = kDir / "layout/libmrqp_plugin_test_layout.so";
  EXPECT_EQ(errorOf([&] { r.loadAll(); }),
            "plugin library " + abs(lib) +
                ": plugin 'test_layout' was built with EIGEN_MAX_ALIGN_BYTES=16, "
                "EIGEN_MAX_STATIC_ALIGN_BYTES=16, alignof(Eigen::Matrix4d)=16, mrqp_core with "
                "32, 32, 32: Eigen objects, strings or configuration nodes would be laid out "
                "differently on the two sides; rebuild it with mrqp's flags (link mrqp::core, "
                "which defines EIGEN_MAX_ALIGN_BYTES=32 and EIGEN_MAX_STATIC_ALIGN_BYTES=32, and "
                "do not redefine them)");
  EXPECT_TRUE(r.types().empty());
}

TEST(Plugins, DifferentEigenHeapAllocatorIsRefused) {
  PluginRegistry r;
  EXPECT_THAT(errorOf([&] { r.load((kDir / "heap/libmrqp_plugin_test_heap.so").string()); }),
              ::testing::HasSubstr("plugin 'test_heap' was built with "
                                   "EIGEN_MALLOC_ALREADY_ALIGNED=1, mrqp_core with 0: "));
}

TEST(Plugins, CodeLinkingTheCoreHasTheCoresBuildFacts) {
  // This test is built like any plugin: mrqp::core's compile definitions and nothing else.
  const BuildFacts mine = MRQP_BUILD_FACTS, core = coreBuildFacts();
  EXPECT_EQ(buildFactsMismatch(mine, core), "");
  EXPECT_EQ(core.eigenMaxAlignBytes, 32);
  EXPECT_EQ(core.eigenMaxStaticAlignBytes, 32);
  EXPECT_EQ(core.alignofMatrix4d, 32);
  BuildFacts other = core;
  other.sizeofString = 8;
  EXPECT_EQ(buildFactsMismatch(other, core), "sizeof(std::string)=8, mrqp_core with 32");
}

TEST(Plugins, DuplicateTypeNameNamesBothFiles) {
  PluginRegistry r;
  r.setSearchPath({kDir / "good", kDir / "dup"});
  EXPECT_EQ(errorOf([&] { r.loadAll(); }), "solver type 'test-echo' is registered twice: by " +
                                               abs(kDir / "good/libmrqp_plugin_test_good.so") +
                                               " and by " +
                                               abs(kDir / "dup/libmrqp_plugin_test_dup.so"));
}

TEST(Plugins, NullRegistrationIsAnErrorNamingTheLibrary) {
  PluginRegistry r;
  const fs::path lib = kDir / "nullreg/libmrqp_plugin_test_nullreg.so";
  EXPECT_EQ(errorOf([&] { r.load(lib.string()); }),
            "plugin library " + abs(lib) +
                ": plugin 'test_nullreg' has no registration function (its entry point returned "
                "a null registerTypes)");
}

TEST(Plugins, ThrowingRegistrationIsAnErrorAndLeavesNothingRegistered) {
  PluginRegistry r;
  const fs::path lib = kDir / "throw/libmrqp_plugin_test_throw.so";
  EXPECT_EQ(errorOf([&] { r.load(lib.string()); }),
            "plugin library " + abs(lib) +
                ": plugin 'test_throw' failed while registering its types: cannot find my "
                "calibration file");
  EXPECT_FALSE(hasType(r, "test-half-registered"));
}

// One bad library among good ones: Skip loads the good ones and names the bad; Refuse loads
// them too, then refuses naming every bad one.
TEST(Plugins, OneBadLibraryDoesNotTakeDownTheOthers) {
  {
    PluginRegistry r;
    r.setSearchPath({kDir / "throw", kDir / "good", kDir / "nullreg"});
    r.loadAll(PluginRegistry::OnFailure::Skip);
    ASSERT_EQ(r.loadFailures().size(), 2u);
    EXPECT_EQ(r.loadFailures()[0].file.filename(), "libmrqp_plugin_test_throw.so");
    EXPECT_EQ(r.loadFailures()[1].file.filename(), "libmrqp_plugin_test_nullreg.so");
    EXPECT_TRUE(hasType(r, "test-echo"));
  }
  PluginRegistry r;
  r.setSearchPath({kDir / "throw", kDir / "good", kDir / "nullreg"});
  const std::string e = errorOf([&] { r.loadAll(); });
  EXPECT_THAT(e, ::testing::StartsWith("2 plugin libraries on the search path could not be"));
  EXPECT_THAT(e, ::testing::HasSubstr("test_throw"));
  EXPECT_THAT(e, ::testing::HasSubstr("test_nullreg"));
}

// A folder with a symlink loop, a dangling link and a link to a folder: passed over.
TEST(Plugins, FolderWithSymlinkLoopsIsScannedWithoutError) {
  const fs::path dir = fs::temp_directory_path() / "mrqp_plugin_loops";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(kDir / "good/libmrqp_plugin_test_good.so", dir / "libmrqp_plugin_test_good.so");
  fs::create_symlink(dir / "libmrqp_plugin_loop.so", dir / "libmrqp_plugin_loop.so");
  fs::create_symlink(dir / "nowhere", dir / "libmrqp_plugin_dangling.so");
  fs::create_directory_symlink(dir, dir / "self");
  PluginRegistry r;
  r.setSearchPath({dir, dir / "self"});
  EXPECT_NO_THROW(r.loadAll());
  EXPECT_TRUE(hasType(r, "test-echo"));
  fs::remove_all(dir);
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
