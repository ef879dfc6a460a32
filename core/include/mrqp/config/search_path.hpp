#pragma once
/// @file
/// Where scenarios and models are found by name, in a build tree and in an installed mrqp.
///
/// The installed data (`<prefix>/share/mrqp/{configs,demos,models}`) is located relative to
/// the libmrqp_core actually loaded, so a prefix moved or given at install time
/// (`cmake --install --prefix`) works. The source tree is searched only when that library is
/// the build tree's own: an installed mrqp never reads the tree it was built from.

#include <filesystem>
#include <string>
#include <vector>

namespace mrqp {

/// The folder holding the libmrqp_core that is running (found with dladdr); empty when the
/// loader cannot tell.
std::filesystem::path coreLibraryDirectory();

/// `<prefix>/share/mrqp` of the running libmrqp_core (`<prefix>/lib/../share/mrqp`, whether
/// or not it exists); empty when coreLibraryDirectory() is.
std::filesystem::path installedDataDirectory();

/// The folders a scenario name is looked up in, in order: the current directory, each
/// folder of MRQP_CONFIG_PATH (colon separated, empty entries skipped), the installed
/// `share/mrqp/configs`, then, for a build-tree libmrqp_core only, the source tree's
/// `configs/`. Duplicates are dropped; folders that do not exist are kept (for messages).
std::vector<std::filesystem::path> scenarioSearchPath();

/// The scenario file `mrqp run NAME` means: `name` itself when it is an existing file (a
/// path wins), else `<dir>/name` or `<dir>/name.yaml` in the first folder of
/// scenarioSearchPath() that has one (`box_lift` finds `configs/box_lift.yaml`). Throws
/// ConfigError naming `name` and listing the folders searched.
std::filesystem::path findScenarioFile(const std::string& name);

/// The folders models are looked up in, in order: each folder of MRQP_MODEL_PATH (colon
/// separated), the installed `share/mrqp/models`, then, for a build-tree libmrqp_core only,
/// the source tree's `models/`.
std::vector<std::filesystem::path> modelSearchPath();

/// A model file given relative to a models folder (`mrqp_humanoid/robot.yaml`): itself when
/// it exists, else the first `<dir>/relative` of modelSearchPath() that exists. Throws
/// ModelError listing the folders searched.
std::filesystem::path findModelFile(const std::filesystem::path& relative);

}  // namespace mrqp
