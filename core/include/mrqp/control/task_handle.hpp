#pragma once
/// @file
/// A typed handle on a task that lives in a controller: created from a typed config through
/// the plugin registry, driven through its own interface (ComTask, TransformTask...), and
/// removed from the controller when the handle is reset or destroyed.

#include <memory>
#include <type_traits>
#include <utility>

#include "mrqp/control/context.hpp"
#include "mrqp/control/controller.hpp"
#include "mrqp/plugin/registry.hpp"

namespace mrqp {

/// Owns the presence of one task in a controller (the controller owns the object). Movable,
/// not copyable; the controller must outlive the handle.
template <class T>
class TaskHandle {
 public:
  TaskHandle() = default;
  /// Adds `task` to `qp` (its start() runs) and keeps it until reset().
  TaskHandle(MultiRobotQp& qp, std::unique_ptr<T> task)
      : qp_(&qp), task_(&static_cast<T&>(qp.addTask(std::move(task)))) {}
  TaskHandle(TaskHandle&& o) noexcept : qp_(o.qp_), task_(std::exchange(o.task_, nullptr)) {}
  /// Takes a handle of a derived task type (e.g. into TaskHandle<Task>, to remove it later).
  template <class U>
  requires std::is_base_of_v<T, U> &&(!std::is_same_v<T, U>)TaskHandle(TaskHandle<U>&& o) noexcept
      : qp_(o.qp_), task_(std::exchange(o.task_, nullptr)) {}
  TaskHandle& operator=(TaskHandle&& o) noexcept {
    if (this != &o) {
      reset();
      qp_ = o.qp_;
      task_ = std::exchange(o.task_, nullptr);
    }
    return *this;
  }
  TaskHandle(const TaskHandle&) = delete;
  TaskHandle& operator=(const TaskHandle&) = delete;
  ~TaskHandle() { reset(); }

  /// Removes the task from the controller (its teardown() runs); nothing when empty.
  void reset() {
    if (task_) qp_->removeTask(*task_);
    task_ = nullptr;
  }
  explicit operator bool() const { return task_ != nullptr; }
  T* get() const { return task_; }
  T* operator->() const { return task_; }
  T& operator*() const { return *task_; }

 private:
  template <class U>
  friend class TaskHandle;
  MultiRobotQp* qp_ = nullptr;
  T* task_ = nullptr;
};

/// Creates a task of handle type T (ComTask, TransformTask, ...) from its typed config
/// through `registry` and adds it to `qp`. Throws PluginError when no loaded plugin
/// provides the type, Error for a config the task refuses (unknown entity, surface...).
template <class T>
TaskHandle<T> addTask(MultiRobotQp& qp, const PluginRegistry& registry,
                      const typename T::Config& config) {
  return TaskHandle<T>(qp, registry.create<T>(config, ControlContext{&qp.world(), qp.options()}));
}

}  // namespace mrqp
