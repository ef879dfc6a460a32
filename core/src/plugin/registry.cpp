#include "mrqp/plugin/registry.hpp"

#include "mrqp/mocap/event_detector.hpp"

#include <dlfcn.h>
#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>

#include "mrqp/error.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

constexpr const char* kPrefix = "libmrqp_plugin_";
constexpr const char* kSuffix = ".so";

std::string joinPaths(const std::vector<fs::path>& dirs) {
  std::string out;
  for (const auto& d : dirs) out += (out.empty() ? "" : ", ") + d.string();
  return out.empty() ? "(empty search path)" : out;
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

bool isPluginFileName(const std::string& name) {
  return name.rfind(kPrefix, 0) == 0 && name.size() > std::string(kSuffix).size() &&
         name.compare(name.size() - 3, 3, kSuffix) == 0;
}

// The folder holding libmrqp_core itself, found from the address of one of its functions.
fs::path coreLibraryDirectory() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&coreLibraryDirectory), &info) && info.dli_fname)
    return fs::absolute(info.dli_fname).parent_path();
  return {};
}

}  // namespace

PluginRegistry::PluginRegistry() : searchPath_(defaultSearchPath()) {}
PluginRegistry::~PluginRegistry() = default;

std::vector<fs::path> PluginRegistry::defaultSearchPath() {
  std::vector<fs::path> dirs;
  auto push = [&](const fs::path& p) {
    if (p.empty()) return;
    const fs::path n = p.lexically_normal();
    if (std::find(dirs.begin(), dirs.end(), n) == dirs.end()) dirs.push_back(n);
  };
  const fs::path core = coreLibraryDirectory();
  if (!core.empty()) push(core / MRQP_PLUGIN_SUBDIR);
  push(MRQP_INSTALL_PLUGIN_DIR);
  if (const char* env = std::getenv("MRQP_PLUGIN_PATH")) {
    std::string s = env;
    std::size_t start = 0;
    while (true) {
      std::size_t c = s.find(':', start);
      push(s.substr(start, c == std::string::npos ? std::string::npos : c - start));
      if (c == std::string::npos) break;
      start = c + 1;
    }
  }
  return dirs;
}

void PluginRegistry::addSearchPath(const fs::path& dir) {
  const fs::path n = dir.lexically_normal();
  if (std::find(searchPath_.begin(), searchPath_.end(), n) == searchPath_.end())
    searchPath_.push_back(n);
}

void PluginRegistry::setSearchPath(std::vector<fs::path> dirs) {
  searchPath_ = std::move(dirs);
}

namespace {

// The plugin files of one folder, sorted. Not recursive; an entry that cannot be followed (a
// symlink loop, a dangling link, no permission) is not a plugin file and is passed over.
std::vector<fs::path> pluginFiles(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return files;
  fs::directory_iterator it(dir, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    std::error_code fileEc;
    if (isPluginFileName(it->path().filename().string()) && it->is_regular_file(fileEc))
      files.push_back(it->path());
  }
  // Directory order is arbitrary; a sorted order makes duplicate reports reproducible.
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

void PluginRegistry::loadAll(OnFailure onFailure) {
  const std::size_t before = failures_.size();
  for (const fs::path& dir : searchPath_)
    for (const fs::path& f : pluginFiles(dir)) {
      if (loadedNames_.count(f.filename().string())) continue;
      try {
        loadFile(f);
      } catch (const PluginError& e) {
        failures_.push_back({f, e.what()});
      }
    }
  if (onFailure == OnFailure::Skip || failures_.size() == before) return;
  if (failures_.size() == before + 1) throw PluginError(failures_.back().message);
  std::string all;
  for (std::size_t i = before; i < failures_.size(); ++i) all += "\n  " + failures_[i].message;
  throw PluginError(fmt::format(
      "{} plugin libraries on the search path could not be loaded (fix or remove them, or set "
      "plugin_errors: skip):{}",
      failures_.size() - before, all));
}

void PluginRegistry::load(const std::string& nameOrPath) {
  if (nameOrPath.find('/') != std::string::npos) {
    if (!fs::exists(nameOrPath))
      throw PluginError(fmt::format("plugin library {}: no such file", nameOrPath));
    if (!loadedNames_.count(fs::path(nameOrPath).filename().string())) loadFile(nameOrPath);
    return;
  }
  const std::string file = kPrefix + nameOrPath + kSuffix;
  if (loadedNames_.count(file)) return;
  for (const fs::path& dir : searchPath_) {
    const fs::path cand = dir / file;
    if (fs::exists(cand)) {
      loadFile(cand);
      return;
    }
  }
  throw PluginError(
      fmt::format("plugin '{}': no {} in the plugin search path (searched: {}); add its folder to "
                  "MRQP_PLUGIN_PATH or to plugin_paths: in the configuration",
                  nameOrPath, file, joinPaths(searchPath_)));
}

void PluginRegistry::loadFile(const fs::path& file) {
  const std::string path = fs::absolute(file).lexically_normal().string();
  // RTLD_LOCAL keeps each plugin's symbols to itself, so two plugins may use the same
  // internal names without clashing.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* err = dlerror();
    throw PluginError(
        fmt::format("plugin library {}: cannot be loaded: {}", path, err ? err : "unknown error"));
  }
  using EntryFn = const PluginEntry* (*)();
  auto entryFn = reinterpret_cast<EntryFn>(dlsym(handle, MRQP_PLUGIN_ENTRY_SYMBOL));
  if (!entryFn) {
    dlclose(handle);
    throw PluginError(fmt::format(
        "plugin library {}: not an mrqp plugin (it does not export '{}'; define it with "
        "MRQP_PLUGIN(...) from <mrqp/plugin/plugin.hpp>)",
        path, MRQP_PLUGIN_ENTRY_SYMBOL));
  }
  const PluginEntry* entry = entryFn();
  if (!entry || entry->abiVersion != kPluginAbiVersion) {
    const int abi = entry ? entry->abiVersion : -1;
    const std::string name = entry && entry->name ? entry->name : "?";
    dlclose(handle);
    throw PluginError(fmt::format(
        "plugin library {}: plugin '{}' was built for plugin ABI version {}, but this mrqp "
        "uses ABI version {}; rebuild the plugin against this mrqp",
        path, name, abi, kPluginAbiVersion));
  }
  // Refused before any of its code runs on core objects: the mismatch would crash instead.
  const BuildFacts core = coreBuildFacts();
  if (const std::string bad = buildFactsMismatch(entry->build, core); !bad.empty()) {
    const std::string name = entry->name ? entry->name : "?";
    dlclose(handle);
    throw PluginError(fmt::format(
        "plugin library {}: plugin '{}' was built with {}: Eigen objects, strings or "
        "configuration nodes would be laid out differently on the two sides; rebuild it with "
        "mrqp's flags (link mrqp::core, which defines EIGEN_MAX_ALIGN_BYTES={} and "
        "EIGEN_MAX_STATIC_ALIGN_BYTES={}, and do not redefine them)",
        path, name, bad, core.eigenMaxAlignBytes, core.eigenMaxStaticAlignBytes));
  }
  registerLibrary(*entry, path);
  loadedNames_.insert(file.filename().string());
  // Never dlclose: factories and the objects they made live in the library's code.
}

void PluginRegistry::registerLibrary(const PluginEntry& entry, const std::string& path) {
  const std::string name = entry.name ? entry.name : "?";
  if (!entry.registerTypes)
    throw PluginError(fmt::format(
        "plugin library {}: plugin '{}' has no registration function (its entry point returned "
        "a null registerTypes)",
        path, name));
  // A registration that throws leaves nothing behind: what it registered is removed again.
  registeringLibrary_ = path;
  std::string failure;
  try {
    entry.registerTypes(*this);
  } catch (const PluginError& e) {
    failure = e.what();
  } catch (const std::exception& e) {
    failure = fmt::format("plugin library {}: plugin '{}' failed while registering its types: {}",
                          path, name, e.what());
  } catch (...) {
    failure = fmt::format(
        "plugin library {}: plugin '{}' failed while registering its types (a non-standard "
        "exception)",
        path, name);
  }
  registeringLibrary_.clear();
  if (failure.empty()) return;
  forgetLibrary(path);
  throw PluginError(failure);
}

void PluginRegistry::forgetLibrary(const std::string& path) {
  auto erase = [&](auto& table) {
    std::erase_if(table, [&](const auto& kv) { return kv.second.library == path; });
  };
  erase(solvers_);
  erase(mocapSources_);
  erase(tasks_);
  erase(constraints_);
  erase(sinks_);
  erase(eventDetectors_);
  erase(estimators_);
  erase(objectKinds_);
  erase(typedTasks_);
}

template <class Factory>
void PluginRegistry::add(std::map<std::string, Entry<Factory>>& table, PluginKind kind,
                         TypeInfo info, Factory factory) {
  auto it = table.find(info.name);
  if (it != table.end())
    throw PluginError(fmt::format(
        "{} type '{}' is registered twice: by {} and by {}", toString(kind), info.name,
        it->second.library, registeringLibrary_.empty() ? "the application" : registeringLibrary_));
  std::string name = info.name;
  table.emplace(name,
                Entry<Factory>{std::move(info), std::move(factory),
                               registeringLibrary_.empty() ? "(built in)" : registeringLibrary_});
}

template <class Factory>
const PluginRegistry::Entry<Factory>& PluginRegistry::lookup(
    const std::map<std::string, Entry<Factory>>& table, PluginKind kind, const ConfigNode& node,
    const std::vector<std::string>& extraKeys) const {
  const char* key = discriminatorOf(kind);
  const ConfigNode typeNode = node.required(key);
  const std::string type = typeNode.as<std::string>();
  auto it = table.find(type);
  if (it == table.end()) {
    std::vector<std::string> names;
    for (const auto& [n, _] : table) names.push_back(n);
    // The usual cause is a plugin built elsewhere that is not on the search path: say how.
    typeNode.fail(fmt::format(
        "unknown {} type '{}' (known {} types: {}); a plugin outside the build and install "
        "folders is found through MRQP_PLUGIN_PATH or plugin_paths: in the scenario",
        toString(kind), type, toString(kind), joinNames(names)));
  }
  // The discriminator and the caller's keys first, then the type's own, as the error lists them.
  std::vector<std::string> keys{key};
  keys.insert(keys.end(), extraKeys.begin(), extraKeys.end());
  const Schema* schema = it->second.info.schema.get();
  if (schema)
    for (const SchemaField& f : schema->fields()) keys.push_back(f.key);
  node.checkKeys(keys);
  if (schema) {
    std::vector<std::string> hidden{key};
    hidden.insert(hidden.end(), extraKeys.begin(), extraKeys.end());
    schema->validate(node.without(hidden));
  }
  return it->second;
}

std::unique_ptr<QpSolver> PluginRegistry::createSolver(const ConfigNode& node) const {
  const auto& e = lookup(solvers_, PluginKind::Solver, node);
  auto solver = e.factory(node.without({"type"}));
  if (!solver) node.fail(fmt::format("solver type '{}' failed to build", e.info.name));
  return solver;
}

std::unique_ptr<MocapSource> PluginRegistry::createMocapSource(const ConfigNode& node) const {
  const auto& e = lookup(mocapSources_, PluginKind::MocapSource, node);
  auto source = e.factory(node.without({"type"}));
  if (!source) node.fail(fmt::format("mocap source type '{}' failed to build", e.info.name));
  return source;
}

std::unique_ptr<Task> PluginRegistry::createTask(const ConfigNode& node,
                                                 const ControlContext& context) const {
  const auto& e = lookup(tasks_, PluginKind::Task, node);
  auto task = e.factory(node.without({"type"}), context);
  if (!task) node.fail(fmt::format("task type '{}' failed to build", e.info.name));
  return task;
}

std::unique_ptr<Task> PluginRegistry::createTask(const std::string& type,
                                                 const std::string& configType, const void* config,
                                                 const ControlContext& context) const {
  auto it = typedTasks_.find(type);
  if (it == typedTasks_.end())
    throw PluginError(fmt::format(
        "no loaded plugin provides task type '{}' with a typed factory ({}; search path: {}; "
        "add folders with MRQP_PLUGIN_PATH or plugin_paths:)",
        type, tasks_.count(type) ? "it is registered for YAML only" : "it is not registered",
        joinPaths(searchPath_)));
  if (it->second.configType != configType)
    throw PluginError(
        fmt::format("task type '{}' of {} takes a config of another C++ type ({}, "
                    "not {}): rebuild the plugin against this mrqp",
                    type, it->second.library, it->second.configType, configType));
  auto task = it->second.factory(config, context);
  if (!task) throw PluginError(fmt::format("task type '{}' failed to build", type));
  return task;
}

std::unique_ptr<Constraint> PluginRegistry::createConstraint(const ConfigNode& node,
                                                             const ControlContext& context) const {
  const auto& e = lookup(constraints_, PluginKind::Constraint, node);
  auto c = e.factory(node.without({"type"}), context);
  if (!c) node.fail(fmt::format("constraint type '{}' failed to build", e.info.name));
  return c;
}

std::unique_ptr<TelemetrySink> PluginRegistry::createTelemetrySink(
    const ConfigNode& node, const TelemetryContext& context) const {
  const auto& e = lookup(sinks_, PluginKind::TelemetrySink, node);
  auto sink = e.factory(node.without({"type"}), context);
  if (!sink) node.fail(fmt::format("telemetry sink type '{}' failed to build", e.info.name));
  return sink;
}

std::unique_ptr<ContactEventDetector> PluginRegistry::createEventDetector(
    const ConfigNode& node) const {
  const auto& e = lookup(eventDetectors_, PluginKind::EventDetector, node);
  auto detector = e.factory(node.without({"type"}));
  if (!detector) node.fail(fmt::format("event detector type '{}' failed to build", e.info.name));
  return detector;
}

std::unique_ptr<InertiaEstimator> PluginRegistry::createEstimator(
    const ConfigNode& node, const EstimatorContext& context) const {
  const auto& e = lookup(estimators_, PluginKind::Estimator, node);
  auto estimator = e.factory(node.without({"type"}), context);
  if (!estimator) node.fail(fmt::format("estimator type '{}' failed to build", e.info.name));
  return estimator;
}

void PluginRegistry::addEstimator(TypeInfo info, EstimatorFactory factory) {
  add(estimators_, PluginKind::Estimator, std::move(info), std::move(factory));
}

ObjectDefinition PluginRegistry::createObject(const ConfigNode& node,
                                              const ObjectContext& context) const {
  std::vector<std::string> common = commonObjectKeys();
  common.erase(common.begin());  // `kind`, the discriminator
  const auto& e = lookup(objectKinds_, PluginKind::ObjectKind, node, common);
  ObjectDefinition made = e.factory(node.without(commonObjectKeys()), context);
  if (!made.model) node.fail(fmt::format("object kind '{}' built no model", e.info.name));
  return made;
}

void PluginRegistry::addEventDetector(TypeInfo info, EventDetectorFactory factory) {
  add(eventDetectors_, PluginKind::EventDetector, std::move(info), std::move(factory));
}

void PluginRegistry::addTelemetrySink(TypeInfo info, TelemetrySinkFactory factory) {
  add(sinks_, PluginKind::TelemetrySink, std::move(info), std::move(factory));
}

void PluginRegistry::addTask(TypeInfo info, TaskFactory factory) {
  add(tasks_, PluginKind::Task, std::move(info), std::move(factory));
}

void PluginRegistry::addTypedTask(std::string type, std::string configType,
                                  TypedTaskFactory factory) {
  const std::string library = registeringLibrary_.empty() ? "(built in)" : registeringLibrary_;
  if (auto it = typedTasks_.find(type); it != typedTasks_.end())
    throw PluginError(
        fmt::format("the typed factory of task type '{}' is registered twice: by {} "
                    "and by {}",
                    type, it->second.library, library));
  typedTasks_.emplace(std::move(type),
                      TypedTask{std::move(configType), std::move(factory), library});
}

void PluginRegistry::addObjectKind(TypeInfo info, ObjectKindFactory factory) {
  add(objectKinds_, PluginKind::ObjectKind, std::move(info), std::move(factory));
}

std::shared_ptr<const Schema> PluginRegistry::schemaOf(PluginKind kind,
                                                       const std::string& name) const {
  for (const RegisteredType& t : types())
    if (t.kind == kind && t.info.name == name) return t.info.schema;
  return nullptr;
}

void PluginRegistry::addConstraint(TypeInfo info, ConstraintFactory factory) {
  add(constraints_, PluginKind::Constraint, std::move(info), std::move(factory));
}

void PluginRegistry::addSolver(TypeInfo info, SolverFactory factory) {
  add(solvers_, PluginKind::Solver, std::move(info), std::move(factory));
}

void PluginRegistry::addMocapSource(TypeInfo info, MocapSourceFactory factory) {
  add(mocapSources_, PluginKind::MocapSource, std::move(info), std::move(factory));
}

std::vector<RegisteredType> PluginRegistry::types() const {
  std::vector<RegisteredType> out;
  for (const auto& [n, e] : solvers_) out.push_back({PluginKind::Solver, e.info, e.library});
  for (const auto& [n, e] : tasks_) out.push_back({PluginKind::Task, e.info, e.library});
  for (const auto& [n, e] : constraints_)
    out.push_back({PluginKind::Constraint, e.info, e.library});
  for (const auto& [n, e] : mocapSources_)
    out.push_back({PluginKind::MocapSource, e.info, e.library});
  for (const auto& [n, e] : sinks_) out.push_back({PluginKind::TelemetrySink, e.info, e.library});
  for (const auto& [n, e] : eventDetectors_)
    out.push_back({PluginKind::EventDetector, e.info, e.library});
  for (const auto& [n, e] : objectKinds_)
    out.push_back({PluginKind::ObjectKind, e.info, e.library});
  for (const auto& [n, e] : estimators_) out.push_back({PluginKind::Estimator, e.info, e.library});
  return out;
}

std::vector<std::string> PluginRegistry::typeNames(PluginKind kind) const {
  std::vector<std::string> out;
  for (const RegisteredType& t : types())
    if (t.kind == kind) out.push_back(t.info.name);
  return out;
}

}  // namespace mrqp
