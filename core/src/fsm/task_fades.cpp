#include "mrqp/fsm/task_fades.hpp"

#include <algorithm>

namespace mrqp {

void TaskFades::supersede(const Task* task) {
  std::erase_if(fades_, [&](const Fade& f) { return f.task == task && !f.owned; });
}

void TaskFades::fadeOut(TaskHandle<Task> task, double now, double duration) {
  if (!task) return;
  supersede(task.get());
  if (!(duration > 0)) return;  // `task` goes out of scope: removed now
  Task* t = task.get();
  fades_.push_back({std::move(task), t, t->weight(), 0.0, now, duration});
}

void TaskFades::fadeIn(Task& task, double weight, double now, double duration) {
  supersede(&task);
  if (!(duration > 0)) {
    task.setWeight(weight);
    return;
  }
  task.setWeight(0.0);
  fades_.push_back({TaskHandle<Task>(), &task, 0.0, weight, now, duration});
}

void TaskFades::update(const MultiRobotQp& qp, double now) {
  for (std::size_t i = 0; i < fades_.size();) {
    Fade& f = fades_[i];
    // A fade-in whose task its owner already removed: nothing left to ramp.
    const bool alive =
        f.owned || std::any_of(qp.tasks().begin(), qp.tasks().end(),
                               [&](const std::unique_ptr<Task>& t) { return t.get() == f.task; });
    const double s = std::clamp((now - f.start) / f.duration, 0.0, 1.0);
    if (alive) f.task->setWeight(f.from + s * (f.to - f.from));
    if (!alive || s >= 1.0) {
      fades_.erase(fades_.begin() + static_cast<std::ptrdiff_t>(i));  // removes a fade-out's task
    } else {
      ++i;
    }
  }
}

}  // namespace mrqp
