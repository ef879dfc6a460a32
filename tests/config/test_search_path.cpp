// Scenario and model lookup by name (mrqp/config/search_path.hpp) from a build tree: the
// current directory, MRQP_CONFIG_PATH / MRQP_MODEL_PATH, the (absent) installed share/mrqp
// of the build tree, then the source tree. The installed case is run by the install test.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "mrqp/config/search_path.hpp"
#include "mrqp/error.hpp"
#include "mrqp/model/urdf.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

const fs::path kSource = fs::path(MRQP_SOURCE_DIR).lexically_normal();
const fs::path kBinary = fs::path(MRQP_BINARY_DIR).lexically_normal();

template <class Fn>
std::string errorOf(Fn fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

void touch(const fs::path& file) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << "scenario: test\n";
}

// A scratch folder as the current directory, with the search variables unset; all restored.
class SearchPath : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / (std::string("mrqp_search_path_") + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "cwd");
    old_ = fs::current_path();
    fs::current_path(dir_ / "cwd");
    ::unsetenv("MRQP_CONFIG_PATH");
    ::unsetenv("MRQP_MODEL_PATH");
  }
  void TearDown() override {
    ::unsetenv("MRQP_CONFIG_PATH");
    ::unsetenv("MRQP_MODEL_PATH");
    fs::current_path(old_);
    fs::remove_all(dir_);
  }
  fs::path dir_, old_;
};

TEST_F(SearchPath, ABareNameFindsTheSourceTreesConfigFromABuildTree) {
  EXPECT_EQ(findScenarioFile("stand"), kSource / "configs/stand.yaml");
  EXPECT_EQ(findScenarioFile("box_lift.yaml"), kSource / "configs/box_lift.yaml");
}

TEST_F(SearchPath, TheOrderIsCurrentDirectoryEnvironmentInstalledSourceTree) {
  ::setenv("MRQP_CONFIG_PATH", ((dir_ / "a").string() + "::" + (dir_ / "b").string()).c_str(), 1);
  const std::vector<fs::path> expected{dir_ / "cwd", dir_ / "a", dir_ / "b",
                                       kBinary / "share/mrqp/configs", kSource / "configs"};
  EXPECT_EQ(scenarioSearchPath(), expected);
}

TEST_F(SearchPath, MrqpConfigPathComesBeforeTheSourceTreeAndTheCurrentDirectoryFirst) {
  touch(dir_ / "a/stand.yaml");
  touch(dir_ / "b/stand.yaml");
  ::setenv("MRQP_CONFIG_PATH", ((dir_ / "a").string() + ":" + (dir_ / "b").string()).c_str(), 1);
  EXPECT_EQ(findScenarioFile("stand"), dir_ / "a/stand.yaml");
  touch(dir_ / "cwd/stand.yaml");
  EXPECT_EQ(findScenarioFile("stand"), dir_ / "cwd/stand.yaml");
  // An existing path is taken as it is, whatever the search path has.
  touch(dir_ / "cwd/sub/stand.yaml");
  EXPECT_EQ(findScenarioFile("sub/stand.yaml"), "sub/stand.yaml");
}

TEST_F(SearchPath, ANameFoundNowhereListsTheFoldersSearched) {
  ::setenv("MRQP_CONFIG_PATH", (dir_ / "a").c_str(), 1);
  EXPECT_EQ(errorOf([] { findScenarioFile("stnad"); }),
            "scenario 'stnad': no such file, and no stnad or stnad.yaml in the scenario search "
            "path (searched: " +
                (dir_ / "cwd").string() + ", " + (dir_ / "a").string() + ", " +
                (kBinary / "share/mrqp/configs").string() + ", " + (kSource / "configs").string() +
                "); give a path to a YAML file, or add its folder to MRQP_CONFIG_PATH");
  EXPECT_EQ(errorOf([] { findScenarioFile("/nowhere/stand.yaml"); }),
            "scenario '/nowhere/stand.yaml': no such file");
}

TEST_F(SearchPath, ModelsComeFromMrqpModelPathThenTheSourceTree) {
  EXPECT_EQ(findModelFile("mrqp_humanoid/robot.yaml"), kSource / "models/mrqp_humanoid/robot.yaml");
  EXPECT_EQ(defaultModelDirectory(), kSource / "models");
  touch(dir_ / "m/mrqp_humanoid/robot.yaml");
  ::setenv("MRQP_MODEL_PATH", (dir_ / "m").c_str(), 1);
  EXPECT_EQ(findModelFile("mrqp_humanoid/robot.yaml"), dir_ / "m/mrqp_humanoid/robot.yaml");
  EXPECT_EQ(defaultModelDirectory(), dir_ / "m");
  EXPECT_EQ(errorOf([] { findModelFile("ghost/robot.yaml"); }),
            "model 'ghost/robot.yaml': no such file, and not in the model search path (searched: " +
                (dir_ / "m").string() + ", " + (kBinary / "share/mrqp/models").string() + ", " +
                (kSource / "models").string() + "); add its models folder to MRQP_MODEL_PATH");
}

TEST_F(SearchPath, TheInstalledDataIsBesideTheLibraryFolder) {
  EXPECT_EQ(coreLibraryDirectory().lexically_normal(), kBinary / "lib");
  EXPECT_EQ(installedDataDirectory(), kBinary / "share/mrqp");
}

}  // namespace
}  // namespace mrqp
