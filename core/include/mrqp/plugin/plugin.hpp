#pragma once
/// @file
/// What a plugin library includes: the registrar it fills and the MRQP_PLUGIN entry macro.
///
/// A plugin is a shared library exporting one C function, `mrqp_plugin_entry`, that returns
/// its ABI version, its build facts (BuildFacts) and a function registering named factories.
/// Each type comes with its schema (mrqp/config/schema.hpp): the registry checks a YAML node
/// against it before the factory runs, and `mrqp plugins`, the docs and `mrqp schema` print it.
/// @code
///   struct MyTaskConfig { std::string name = "my_task"; double weight = 1; };
///   static const mrqp::Binding<MyTaskConfig> binding = ...;  // the keys, with their docs
///   MRQP_PLUGIN("my_tasks") {
///     registrar.addTask({"my_task", "What it does", binding.schema()},
///                       [](const mrqp::ConfigNode& cfg, const mrqp::ControlContext& ctx) {
///                         return std::make_unique<MyTask>(binding.load(cfg), ctx);
///                       });
///   }
/// @endcode

#include <functional>
#include <memory>
#include <string>
#include <typeinfo>
#include <vector>

#include "mrqp/config/config.hpp"
#include "mrqp/config/schema.hpp"
#include "mrqp/plugin/build_facts.hpp"

namespace mrqp {

/// Bumped whenever an interface a plugin implements, or the registrar, changes layout.
/// 2: PluginEntry records the plugin's BuildFacts; TypeInfo carries a schema; typed tasks and
/// object kinds. 3: estimators.
inline constexpr int kPluginAbiVersion = 3;

/// The kinds of plugin types the registry knows.
enum class PluginKind {
  Solver,
  Task,
  Constraint,
  MocapSource,
  TelemetrySink,
  EventDetector,
  ObjectKind,
  Estimator
};
/// "solver", "task", ...
const char* toString(PluginKind kind);
/// The key of a YAML node that names the type: `type`, or `kind` for scenario objects.
const char* discriminatorOf(PluginKind kind);

/// Description of a registered type.
struct TypeInfo {
  std::string name;  ///< Name used in YAML `type:` (e.g. "dense-active-set").
  std::string doc;   ///< One-line description.
  /// The keys it accepts besides `type` (checked by the registry before the factory runs).
  std::shared_ptr<const Schema> schema;
};

class QpSolver;
class MocapSource;
class Task;
class Constraint;
struct ControlContext;
class TelemetrySink;
struct TelemetryContext;
class ContactEventDetector;
struct ObjectDefinition;
struct ObjectContext;
class InertiaEstimator;
struct EstimatorContext;

/// Builds a solver from its YAML node (already checked against TypeInfo::schema).
using SolverFactory = std::function<std::unique_ptr<QpSolver>(const ConfigNode&)>;
/// Builds a task from its YAML node and the world it acts on.
using TaskFactory = std::function<std::unique_ptr<Task>(const ConfigNode&, const ControlContext&)>;
/// Builds a task from a typed config (`config` points to the type's Config struct).
using TypedTaskFactory =
    std::function<std::unique_ptr<Task>(const void* config, const ControlContext&)>;
/// Builds a constraint from its YAML node and the world it acts on.
using ConstraintFactory =
    std::function<std::unique_ptr<Constraint>(const ConfigNode&, const ControlContext&)>;
/// Builds a telemetry sink from its YAML node and the run's output folder.
using TelemetrySinkFactory =
    std::function<std::unique_ptr<TelemetrySink>(const ConfigNode&, const TelemetryContext&)>;
/// Builds a mocap source from its YAML node.
using MocapSourceFactory = std::function<std::unique_ptr<MocapSource>(const ConfigNode&)>;
/// Builds a contact-event detector from its YAML node.
using EventDetectorFactory =
    std::function<std::unique_ptr<ContactEventDetector>(const ConfigNode&)>;
/// Builds an object estimator from its YAML node and the world it estimates in.
using EstimatorFactory =
    std::function<std::unique_ptr<InertiaEstimator>(const ConfigNode&, const EstimatorContext&)>;
/// Builds a scenario object (its model, kind and springs) from its YAML section.
using ObjectKindFactory = std::function<ObjectDefinition(const ConfigNode&, const ObjectContext&)>;

/// Handed to a plugin's entry point to register its types. Registration only records
/// factories; nothing is constructed until a configuration asks for the type by name.
class PluginRegistrar {
 public:
  virtual ~PluginRegistrar() = default;
  /// Registers a QP solver type.
  virtual void addSolver(TypeInfo info, SolverFactory factory) = 0;
  /// Registers a task type.
  virtual void addTask(TypeInfo info, TaskFactory factory) = 0;
  /// Registers the typed factory of task type `type` (registered with addTask), whose config
  /// is the C++ type named `configType` (typeid(...).name()). Use registerTypedTask.
  virtual void addTypedTask(std::string type, std::string configType, TypedTaskFactory factory) = 0;
  /// Registers a constraint type.
  virtual void addConstraint(TypeInfo info, ConstraintFactory factory) = 0;
  /// Registers a mocap source type.
  virtual void addMocapSource(TypeInfo info, MocapSourceFactory factory) = 0;
  /// Registers a telemetry sink type.
  virtual void addTelemetrySink(TypeInfo info, TelemetrySinkFactory factory) = 0;
  /// Registers a contact-event detector type.
  virtual void addEventDetector(TypeInfo info, EventDetectorFactory factory) = 0;
  /// Registers a kind of scenario object (`objects: {name: {kind: ...}}`).
  virtual void addObjectKind(TypeInfo info, ObjectKindFactory factory) = 0;
  /// Registers an object estimator type (`estimators: [{type: ...}]`).
  virtual void addEstimator(TypeInfo info, EstimatorFactory factory) = 0;
};

/// Registers `factory` (const Handle::Config&, const ControlContext&) -> unique_ptr<Impl>,
/// Impl derived from Handle, as the typed factory of task type Handle::kType: core then
/// creates it with PluginRegistry::create<Handle>.
template <class Handle, class Factory>
void registerTypedTask(PluginRegistrar& registrar, Factory factory) {
  using Config = typename Handle::Config;
  registrar.addTypedTask(
      Handle::kType, typeid(Config).name(),
      [factory](const void* config, const ControlContext& ctx) -> std::unique_ptr<Task> {
        std::unique_ptr<Handle> made = factory(*static_cast<const Config*>(config), ctx);
        return made;
      });
}

/// What `mrqp_plugin_entry` returns. New fields go last: the loader reads `abiVersion` (and
/// `name`) of a plugin of any version to tell it about an ABI mismatch.
struct PluginEntry {
  int abiVersion;                           ///< Must equal kPluginAbiVersion.
  const char* name;                         ///< Plugin (library) name, for messages.
  void (*registerTypes)(PluginRegistrar&);  ///< Registers the plugin's types.
  BuildFacts build;  ///< The plugin's MRQP_BUILD_FACTS; must equal the core's.
};

}  // namespace mrqp

/// Name of the C entry point every plugin exports.
#define MRQP_PLUGIN_ENTRY_SYMBOL "mrqp_plugin_entry"

/// Defines the plugin's entry point; the body that follows registers types on `registrar`.
#define MRQP_PLUGIN(PLUGIN_NAME)                                                        \
  static void mrqpRegisterPluginTypes(::mrqp::PluginRegistrar& registrar);              \
  extern "C" __attribute__((visibility("default"))) const ::mrqp::PluginEntry*          \
  mrqp_plugin_entry() {                                                                 \
    static const ::mrqp::PluginEntry entry{::mrqp::kPluginAbiVersion, PLUGIN_NAME,      \
                                           &mrqpRegisterPluginTypes, MRQP_BUILD_FACTS}; \
    return &entry;                                                                      \
  }                                                                                     \
  static void mrqpRegisterPluginTypes([[maybe_unused]] ::mrqp::PluginRegistrar& registrar)
