// Task tracking: every task's error over the run (rms, max) and at the end; a pose task
// driving its orientation alone reports its orientation error, others their position's.

#include <algorithm>
#include <cmath>
#include <map>

#include "observers.hpp"

namespace mrqp::observers {

double taskError(const Task& task) {
  const Eigen::VectorXd& e = task.error();
  if (e.size() == 6 && task.rows().dimensionWeights().head<3>().isZero()) return e.tail<3>().norm();
  return e.size() >= 3 ? e.head<3>().norm() : e.norm();
}

namespace {

class TaskTracking final : public RunObserver {
 public:
  void afterStep(Run& run) override {
    for (const auto& task : run.qp().tasks()) {
      const double e = taskError(*task);
      Sums& s = sums_[task->name()];
      s.squares += e * e;
      s.max = std::max(s.max, e);
      ++s.count;
    }
  }

  void end(Run& run, RunSummary& summary) override {
    for (const auto& [name, s] : sums_) {
      const Task* t = run.qp().findTask(name);
      const double last =
          t ? (t->error().size() >= 3 ? t->error().head<3>().norm() : t->error().norm()) : 0.0;
      summary.tracking.push_back({name, std::sqrt(s.squares / std::max(1, s.count)), s.max, last});
    }
  }

 private:
  struct Sums {
    double squares = 0, max = 0;
    int count = 0;
  };
  std::map<std::string, Sums> sums_;
};

}  // namespace

std::unique_ptr<RunObserver> makeTaskTracking() {
  return std::make_unique<TaskTracking>();
}

}  // namespace mrqp::observers
