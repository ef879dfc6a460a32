#pragma once
/// @file
/// What a plugin library includes: the registrar it fills and the MRQP_PLUGIN entry macro.
///
/// A plugin is a shared library exporting one C function, `mrqp_plugin_entry`, that returns
/// its ABI version, its build facts (BuildFacts) and a function registering named factories:
/// @code
///   MRQP_PLUGIN("my_tasks") {
///     registrar.addTask({"my_task", "What it does", {{"weight", "number", "1", "task weight"}}},
///                       [](const mrqp::ConfigNode& cfg, const mrqp::ControlContext& ctx) {...});
///   }
/// @endcode

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mrqp/config/config.hpp"
#include "mrqp/plugin/build_facts.hpp"

namespace mrqp {

/// Bumped whenever an interface a plugin implements, or the registrar, changes layout.
/// 2: PluginEntry records the plugin's BuildFacts.
inline constexpr int kPluginAbiVersion = 2;

/// The kinds of plugin types the registry knows.
enum class PluginKind { Solver, Task, Constraint, MocapSource, TelemetrySink, EventDetector };
/// "solver", "task", ...
const char* toString(PluginKind kind);

/// One parameter a plugin type accepts in YAML, for `mrqp plugins` and key checking.
struct ParamInfo {
  std::string name;  ///< YAML key.
  /// "number", "string", "bool", "vector", "list", "map", or alternatives ("string or
  /// vector"): shown by `mrqp plugins`; the factory checks the value itself.
  std::string type;
  std::string defaultValue;  ///< Empty when required.
  std::string doc;           ///< One line: meaning and unit.
  bool required = false;
};

/// Description of a registered type.
struct TypeInfo {
  std::string name;               ///< Name used in YAML `type:` (e.g. "dense-active-set").
  std::string doc;                ///< One-line description.
  std::vector<ParamInfo> params;  ///< Accepted keys besides `type`.
};

class QpSolver;
class MocapSource;
class Task;
class Constraint;
struct ControlContext;
class TelemetrySink;
struct TelemetryContext;
class ContactEventDetector;

/// Builds a solver from its YAML node (already checked against TypeInfo::params).
using SolverFactory = std::function<std::unique_ptr<QpSolver>(const ConfigNode&)>;
/// Builds a task from its YAML node and the world it acts on.
using TaskFactory = std::function<std::unique_ptr<Task>(const ConfigNode&, const ControlContext&)>;
/// Builds a constraint from its YAML node and the world it acts on.
using ConstraintFactory =
    std::function<std::unique_ptr<Constraint>(const ConfigNode&, const ControlContext&)>;
/// Builds a telemetry sink from its YAML node and the run's output folder.
using TelemetrySinkFactory =
    std::function<std::unique_ptr<TelemetrySink>(const ConfigNode&, const TelemetryContext&)>;
/// Builds a mocap source from its YAML node (already checked against TypeInfo::params).
using MocapSourceFactory = std::function<std::unique_ptr<MocapSource>(const ConfigNode&)>;
/// Builds a contact-event detector from its YAML node (already checked against
/// TypeInfo::params).
using EventDetectorFactory =
    std::function<std::unique_ptr<ContactEventDetector>(const ConfigNode&)>;

/// Handed to a plugin's entry point to register its types. Registration only records
/// factories; nothing is constructed until a configuration asks for the type by name.
class PluginRegistrar {
 public:
  virtual ~PluginRegistrar() = default;
  /// Registers a QP solver type.
  virtual void addSolver(TypeInfo info, SolverFactory factory) = 0;
  /// Registers a task type.
  virtual void addTask(TypeInfo info, TaskFactory factory) = 0;
  /// Registers a constraint type.
  virtual void addConstraint(TypeInfo info, ConstraintFactory factory) = 0;
  /// Registers a mocap source type.
  virtual void addMocapSource(TypeInfo info, MocapSourceFactory factory) = 0;
  /// Registers a telemetry sink type.
  virtual void addTelemetrySink(TypeInfo info, TelemetrySinkFactory factory) = 0;
  /// Registers a contact-event detector type. Declared last and not pure, so that plugins
  /// built before it existed keep their vtable slots and other registrars need not define
  /// it (the default throws PluginError naming the type).
  virtual void addEventDetector(TypeInfo info, EventDetectorFactory factory);
};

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
