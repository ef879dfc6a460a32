#include "mrqp/config/search_path.hpp"

#include <dlfcn.h>
#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>

#include "mrqp/error.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

// Set by core/CMakeLists.txt. The share folder relative to the library folder is a relative
// path on purpose ("../share/mrqp"): the prefix is only known where the library ends up.
#ifndef MRQP_DATA_DIR_FROM_LIBRARY
#define MRQP_DATA_DIR_FROM_LIBRARY "../share/mrqp"
#endif

void pushUnique(std::vector<fs::path>& dirs, const fs::path& dir) {
  if (dir.empty()) return;
  const fs::path n = dir.lexically_normal();
  if (std::find(dirs.begin(), dirs.end(), n) == dirs.end()) dirs.push_back(n);
}

void pushEnvironmentPath(std::vector<fs::path>& dirs, const char* variable) {
  const char* env = std::getenv(variable);
  if (!env) return;
  const std::string s = env;
  std::size_t start = 0;
  while (true) {
    const std::size_t colon = s.find(':', start);
    pushUnique(dirs,
               s.substr(start, colon == std::string::npos ? std::string::npos : colon - start));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
}

// The source tree's `sub` folder when the running libmrqp_core is the build tree's own (its
// folder is the one this library was built into), else empty: an installed library must
// not depend on the tree it came from still being there.
fs::path sourceTreeFolder(const char* sub) {
#if defined(MRQP_BUILD_LIBRARY_DIR) && defined(MRQP_SOURCE_DIR)
  std::error_code ec;
  const fs::path core = coreLibraryDirectory();
  if (!core.empty() && fs::equivalent(core, MRQP_BUILD_LIBRARY_DIR, ec))
    return fs::path(MRQP_SOURCE_DIR) / sub;
#else
  (void)sub;
#endif
  return {};
}

std::string joinPaths(const std::vector<fs::path>& dirs) {
  std::string out;
  for (const fs::path& d : dirs) out += (out.empty() ? "" : ", ") + d.string();
  return out.empty() ? "(empty search path)" : out;
}

bool isFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

}  // namespace

fs::path coreLibraryDirectory() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&coreLibraryDirectory), &info) && info.dli_fname)
    return fs::absolute(info.dli_fname).parent_path();
  return {};
}

fs::path installedDataDirectory() {
  const fs::path core = coreLibraryDirectory();
  if (core.empty()) return {};
  return (core / MRQP_DATA_DIR_FROM_LIBRARY).lexically_normal();
}

std::vector<fs::path> scenarioSearchPath() {
  std::vector<fs::path> dirs;
  std::error_code ec;
  pushUnique(dirs, fs::current_path(ec));
  pushEnvironmentPath(dirs, "MRQP_CONFIG_PATH");
  const fs::path data = installedDataDirectory();
  if (!data.empty()) pushUnique(dirs, data / "configs");
  pushUnique(dirs, sourceTreeFolder("configs"));
  return dirs;
}

fs::path findScenarioFile(const std::string& name) {
  if (isFile(name)) return name;
  const fs::path asked(name);
  std::vector<fs::path> dirs;
  if (asked.is_relative() && !name.empty()) dirs = scenarioSearchPath();
  // `stand` means stand.yaml; a name with its extension is taken as it is.
  std::vector<std::string> files{name};
  if (asked.extension() != ".yaml" && asked.extension() != ".yml") files.push_back(name + ".yaml");
  for (const fs::path& dir : dirs)
    for (const std::string& f : files)
      if (isFile(dir / f)) return dir / f;
  if (dirs.empty()) throw ConfigError(fmt::format("scenario '{}': no such file", name));
  throw ConfigError(fmt::format(
      "scenario '{}': no such file, and no {} in the scenario search path (searched: {}); give "
      "a path to a YAML file, or add its folder to MRQP_CONFIG_PATH",
      name, fmt::join(files, " or "), joinPaths(dirs)));
}

std::vector<fs::path> modelSearchPath() {
  std::vector<fs::path> dirs;
  pushEnvironmentPath(dirs, "MRQP_MODEL_PATH");
  const fs::path data = installedDataDirectory();
  if (!data.empty()) pushUnique(dirs, data / "models");
  pushUnique(dirs, sourceTreeFolder("models"));
  return dirs;
}

fs::path findModelFile(const fs::path& relative) {
  std::error_code ec;
  if (fs::exists(relative, ec)) return relative;
  const std::vector<fs::path> dirs = modelSearchPath();
  if (relative.is_relative())
    for (const fs::path& dir : dirs)
      if (fs::exists(dir / relative, ec)) return dir / relative;
  throw ModelError(
      fmt::format("model '{}': no such file, and not in the model search path (searched: {}); "
                  "add its models folder to MRQP_MODEL_PATH",
                  relative.string(), joinPaths(dirs)));
}

}  // namespace mrqp
