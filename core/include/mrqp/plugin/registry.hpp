#pragma once
/// @file
/// Finding, loading and instantiating plugins by type name.

#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <typeinfo>
#include <vector>

#include "mrqp/control/context.hpp"
#include "mrqp/control/estimator.hpp"
#include "mrqp/control/object_kind.hpp"
#include "mrqp/control/telemetry.hpp"
#include "mrqp/plugin/plugin.hpp"
// ContactEventDetector: mrqp/mocap/event_detector.hpp (not included here: its scene types
// would clash with the renderer's in files that include both).
#include "mrqp/mocap/mocap_source.hpp"
#include "mrqp/qp/constraint.hpp"
#include "mrqp/qp/qp_solver.hpp"
#include "mrqp/qp/task.hpp"

namespace mrqp {

/// A registered type, for listings (`mrqp plugins`).
struct RegisteredType {
  PluginKind kind;
  TypeInfo info;
  std::string library;  ///< File of the plugin that registered it.
};

/// Loads plugin libraries from a search path and creates instances of their types by name.
///
/// The search path is, in order: the plugin folder beside libmrqp_core (the build tree or
/// the install prefix), the configured install prefix, each folder of `MRQP_PLUGIN_PATH`
/// (colon separated), then folders added with addSearchPath (a config's `plugin_paths:`).
/// A plugin file name found in several folders is loaded from the first only. Libraries
/// stay loaded for the life of the process, so instances may outlive the registry.
class PluginRegistry final : public PluginRegistrar {
 public:
  /// A registry with the default search path and nothing loaded.
  PluginRegistry();
  ~PluginRegistry() override;
  PluginRegistry(const PluginRegistry&) = delete;
  PluginRegistry& operator=(const PluginRegistry&) = delete;

  /// The default search path (see the class comment), without config folders.
  static std::vector<std::filesystem::path> defaultSearchPath();
  /// Appends a folder to the search path.
  void addSearchPath(const std::filesystem::path& dir);
  /// Replaces the whole search path (tests, embedding applications).
  void setSearchPath(std::vector<std::filesystem::path> dirs);
  const std::vector<std::filesystem::path>& searchPath() const { return searchPath_; }

  /// What loadAll does with a library that cannot be loaded.
  enum class OnFailure {
    Refuse,  ///< Load the others, then throw PluginError naming every library that failed.
    Skip,    ///< Load the others and keep the failures in loadFailures().
  };
  /// A library loadAll could not load: it registered nothing.
  struct LoadFailure {
    std::filesystem::path file;
    std::string message;  ///< The PluginError's message (it names the library).
  };
  /// Loads every `libmrqp_plugin_*.so` on the search path that is not loaded yet. One bad
  /// library never stops the others from loading.
  void loadAll(OnFailure onFailure = OnFailure::Refuse);
  /// Libraries loadAll could not load, in the order met.
  const std::vector<LoadFailure>& loadFailures() const { return failures_; }
  /// Loads one plugin: a file path, or a name NAME found as `libmrqp_plugin_NAME.so` on the
  /// search path. Throws PluginError: not found (listing the folders searched), no such file
  /// (a path), cannot be loaded (dlopen's message), not a plugin (no entry point), ABI
  /// mismatch, or a type name another library already registered.
  void load(const std::string& nameOrPath);

  /// Every registered type, by kind then name.
  std::vector<RegisteredType> types() const;
  /// Names of the registered types of one kind, sorted.
  std::vector<std::string> typeNames(PluginKind kind) const;

  /// Creates the solver described by `node` (`type:` plus its parameters). Throws
  /// ConfigError naming the file, line and key for an unknown type (listing the known ones),
  /// an unknown parameter, or a bad value.
  std::unique_ptr<QpSolver> createSolver(const ConfigNode& node) const;

  /// Creates the task described by `node` for the world in `context`; errors as for
  /// createSolver, plus the task's own (unknown entity, missing link, bad stiffness...).
  std::unique_ptr<Task> createTask(const ConfigNode& node, const ControlContext& context) const;
  /// Creates a task of type `type` from a typed config (`config` points to an object of the
  /// C++ type named `configType`). Throws PluginError when no loaded plugin provides the type
  /// or its typed factory, or the config type differs; Error for a config the task refuses.
  std::unique_ptr<Task> createTask(const std::string& type, const std::string& configType,
                                   const void* config, const ControlContext& context) const;
  /// Creates a task through its typed handle H (ComTask, TransformTask, ...) from H::Config.
  template <class H>
  std::unique_ptr<H> create(const typename H::Config& config, const ControlContext& context) const {
    std::unique_ptr<Task> t =
        createTask(H::kType, typeid(typename H::Config).name(), &config, context);
    return std::unique_ptr<H>(static_cast<H*>(t.release()));
  }
  /// Builds the object described by `node` (its `kind:` and the kind's keys; the keys every
  /// object has are left to the caller); errors as for createSolver.
  ObjectDefinition createObject(const ConfigNode& node, const ObjectContext& context) const;
  /// Creates the constraint described by `node`; errors as for createTask.
  std::unique_ptr<Constraint> createConstraint(const ConfigNode& node,
                                               const ControlContext& context) const;
  /// Creates the mocap source described by `node` (`type:` plus parameters); errors as
  /// for createSolver.
  std::unique_ptr<MocapSource> createMocapSource(const ConfigNode& node) const;
  /// Creates the contact-event detector described by `node` (`type:` plus parameters);
  /// errors as for createSolver.
  std::unique_ptr<ContactEventDetector> createEventDetector(const ConfigNode& node) const;
  void addEventDetector(TypeInfo info, EventDetectorFactory factory) override;
  /// Creates the object estimator described by `node`; errors as for createSolver, plus the
  /// estimator's own (unknown object...).
  std::unique_ptr<InertiaEstimator> createEstimator(const ConfigNode& node,
                                                    const EstimatorContext& context) const;
  void addEstimator(TypeInfo info, EstimatorFactory factory) override;

  void addSolver(TypeInfo info, SolverFactory factory) override;
  void addMocapSource(TypeInfo info, MocapSourceFactory factory) override;
  void addTelemetrySink(TypeInfo info, TelemetrySinkFactory factory) override;
  /// Creates the telemetry sink described by `node`; errors as for createSolver.
  std::unique_ptr<TelemetrySink> createTelemetrySink(const ConfigNode& node,
                                                     const TelemetryContext& context) const;
  void addTask(TypeInfo info, TaskFactory factory) override;
  void addTypedTask(std::string type, std::string configType, TypedTaskFactory factory) override;
  void addConstraint(TypeInfo info, ConstraintFactory factory) override;
  void addObjectKind(TypeInfo info, ObjectKindFactory factory) override;
  /// The schema of registered type `name` of `kind`, or null.
  std::shared_ptr<const Schema> schemaOf(PluginKind kind, const std::string& name) const;

 private:
  template <class Factory>
  struct Entry {
    TypeInfo info;
    Factory factory;
    std::string library;
  };
  // Looks a type up for `node` by its discriminator, checks the node against the type's
  // schema (`extraKeys` are the caller's); fails naming the known types.
  template <class Factory>
  const Entry<Factory>& lookup(const std::map<std::string, Entry<Factory>>& table, PluginKind kind,
                               const ConfigNode& node,
                               const std::vector<std::string>& extraKeys = {}) const;
  template <class Factory>
  void add(std::map<std::string, Entry<Factory>>& table, PluginKind kind, TypeInfo info,
           Factory factory);
  void loadFile(const std::filesystem::path& file);
  void registerLibrary(const PluginEntry& entry, const std::string& path);
  void forgetLibrary(const std::string& path);
  std::vector<LoadFailure> failures_;

  std::vector<std::filesystem::path> searchPath_;
  std::set<std::string> loadedNames_;  // file names already loaded
  std::string registeringLibrary_;     // set while a plugin's entry point runs
  std::map<std::string, Entry<SolverFactory>> solvers_;
  std::map<std::string, Entry<MocapSourceFactory>> mocapSources_;
  std::map<std::string, Entry<TaskFactory>> tasks_;
  std::map<std::string, Entry<ConstraintFactory>> constraints_;
  std::map<std::string, Entry<TelemetrySinkFactory>> sinks_;
  std::map<std::string, Entry<EventDetectorFactory>> eventDetectors_;
  std::map<std::string, Entry<EstimatorFactory>> estimators_;
  std::map<std::string, Entry<ObjectKindFactory>> objectKinds_;
  struct TypedTask {
    std::string configType;
    TypedTaskFactory factory;
    std::string library;
  };
  std::map<std::string, TypedTask> typedTasks_;
};

}  // namespace mrqp
