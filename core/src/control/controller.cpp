#include "mrqp/control/controller.hpp"

#include <algorithm>
#include <cctype>

#include <fmt/format.h>

#include "mrqp/error.hpp"

namespace mrqp {
namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

MultiRobotQp::MultiRobotQp(World& world, std::unique_ptr<QpSolver> solver,
                           ControllerOptions options)
    : world_(world), solver_(std::move(solver)), options_(options) {
  if (!solver_) throw Error("controller: no QP solver");
  if (!(options_.dt > 0))
    throw Error(fmt::format("controller: dt must be positive, got {}", options_.dt));
  assembler_.setRegularization(options_.accelerationRegularization, options_.forceRegularization);
  setMode(options_.mode);
}

MultiRobotQp::~MultiRobotQp() {
  for (auto& t : tasks_) t->teardown();
  for (auto& c : constraints_) c->teardown();
}

void MultiRobotQp::setMode(ControllerMode mode) {
  options_.mode = mode;
  for (int i = 0; i < world_.numEntities(); ++i) {
    Entity& e = world_.entity(i);
    const bool object = e.kind() == EntityKind::Object || e.kind() == EntityKind::Articulated;
    e.setInQp(!(object && mode == ControllerMode::SingleRobot));
  }
  world_.touch();
}

Task& MultiRobotQp::addTask(std::unique_ptr<Task> task) {
  if (findTask(task->name()))
    throw Error(fmt::format("controller: a task named '{}' already exists", task->name()));
  task->start();
  tasks_.push_back(std::move(task));
  listsChanged_ = true;
  return *tasks_.back();
}

bool MultiRobotQp::removeTask(std::string_view name) {
  for (auto it = tasks_.begin(); it != tasks_.end(); ++it)
    if ((*it)->name() == name) {
      (*it)->teardown();
      tasks_.erase(it);
      listsChanged_ = true;
      return true;
    }
  return false;
}

bool MultiRobotQp::removeTask(const Task& task) {
  for (auto it = tasks_.begin(); it != tasks_.end(); ++it)
    if (it->get() == &task) {
      (*it)->teardown();
      tasks_.erase(it);
      listsChanged_ = true;
      return true;
    }
  return false;
}

Task* MultiRobotQp::findTask(std::string_view name) {
  for (auto& t : tasks_)
    if (t->name() == name) return t.get();
  return nullptr;
}

Constraint& MultiRobotQp::addConstraint(std::unique_ptr<Constraint> constraint) {
  if (findConstraint(constraint->name()))
    throw Error(
        fmt::format("controller: a constraint named '{}' already exists", constraint->name()));
  constraint->start();
  constraints_.push_back(std::move(constraint));
  listsChanged_ = true;
  return *constraints_.back();
}

bool MultiRobotQp::removeConstraint(std::string_view name) {
  for (auto it = constraints_.begin(); it != constraints_.end(); ++it)
    if ((*it)->name() == name) {
      (*it)->teardown();
      constraints_.erase(it);
      listsChanged_ = true;
      return true;
    }
  return false;
}

Constraint* MultiRobotQp::findConstraint(std::string_view name) {
  for (auto& c : constraints_)
    if (c->name() == name) return c.get();
  return nullptr;
}

void MultiRobotQp::rebuildLayout() {
  layout_.clear();
  for (int i = 0; i < world_.numEntities(); ++i) {
    const Entity& e = world_.entity(i);
    if (e.nv() == 0 || !e.inQp()) continue;
    std::vector<std::string> cols;
    for (int k = 0; k < e.nv(); ++k) cols.push_back(e.model().dofName(k));
    layout_.addBlock(VariableBlock::Kind::Acceleration, i, e.nv(), e.name(), std::move(cols));
  }
  for (int c = 0; c < static_cast<int>(world_.contacts().size()); ++c) {
    if (!world_.contactInQp(c) && !world_.contactOneSided(c)) continue;
    const Contact& ct = world_.contact(c);
    std::vector<std::string> cols;
    for (int p = 0; p < ct.numPoints(); ++p)
      for (int g = 0; g < ct.generatorsPerPoint(); ++g)
        cols.push_back(fmt::format("p{}.g{}", p, g));
    layout_.addBlock(VariableBlock::Kind::ContactForce, c, ct.numGenerators(), ct.name,
                     std::move(cols));
  }
  taskView_.clear();
  constraintView_.clear();
  for (auto& t : tasks_) {
    t->layoutChanged(layout_);
    taskView_.push_back(t.get());
  }
  for (auto& c : constraints_) {
    c->layoutChanged(layout_);
    constraintView_.push_back(c.get());
  }
  assembler_.layoutChanged(layout_, taskView_, constraintView_);
  solver_->reset();
  wrenches_.assign(world_.contacts().size(), Vector6d::Zero());
  pointForces_.clear();
  for (const Contact& c : world_.contacts())
    pointForces_.push_back(Matrix3Xd::Zero(3, c.numPoints()));
  int maxNv = 0;
  for (int i = 0; i < world_.numEntities(); ++i) maxNv = std::max(maxNv, world_.entity(i).nv());
  scratchTau_.setZero(maxNv);
  builtVersion_ = world_.topologyVersion();
  listsChanged_ = false;
}

const TickReport& MultiRobotQp::tick() {
  const auto t0 = Clock::now();
  world_.updateDynamics();
  const auto t1 = Clock::now();
  report_.layoutRebuilt = false;
  if (listsChanged_ || builtVersion_ != world_.topologyVersion()) {
    rebuildLayout();
    report_.layoutRebuilt = true;
  }
  for (auto& t : tasks_) t->update();
  for (auto& c : constraints_) c->update();
  assembler_.assemble(taskView_, constraintView_);
  const auto t2 = Clock::now();
  solver_->solve(assembler_.problem(), solution_);
  const auto t3 = Clock::now();
  report_.dynamicsSeconds = seconds(t0, t1);
  report_.assemblySeconds = seconds(t1, t2);
  report_.solveSeconds = seconds(t2, t3);
  report_.iterations = solution_.iterations;
  report_.status = solution_.status;
  if (report_.status == QpStatus::Optimal && !solution_.x.allFinite())
    report_.status = QpStatus::NumericalFailure;
  if (report_.status == QpStatus::Optimal) {
    if (!report_.failure.empty()) report_.failure.clear();
    scatter();
  } else {
    const std::string rows = summarizeConflict();
    report_.failure =
        fmt::format("QP {} at t = {:.3f} s ({} variables, {} equalities, {} inequalities){}{}",
                    toString(report_.status), world_.time(), layout_.size(),
                    assembler_.problem().numEqualities(), assembler_.problem().numInequalities(),
                    rows.empty() ? "" : "; offending rows: ", rows);
    for (int i = 0; i < world_.numEntities(); ++i) world_.entity(i).mutableQdd().setZero();
  }
  return report_;
}

namespace {

// Rows of one family (a contact's cone generators, an entity's dynamics rows) share the
// part of their description before the point or generator index.
std::string rowFamily(const std::string& d) {
  if (const auto b = d.find("] "); b != std::string::npos && d.find('[') < b)
    return d.substr(0, b + 1);
  for (std::size_t p = d.find(".p"); p != std::string::npos; p = d.find(".p", p + 1))
    if (p + 2 < d.size() && std::isdigit(static_cast<unsigned char>(d[p + 2])))
      return d.substr(0, p);
  return d;
}

}  // namespace

std::string MultiRobotQp::summarizeConflict() const {
  // The violated row first, then the active rows it depends on, a family per entry (its
  // first row, and how many alike): a conflict at a humanoid's grasp spans a hundred rows.
  constexpr std::size_t kMaxFamilies = 14;
  std::vector<std::pair<std::string, int>> families;  // first description, rows alike
  std::vector<std::string> keys;
  for (const QpRowRef& r : solution_.conflict) {
    const std::string d = assembler_.description().describe(r);
    const std::string key = rowFamily(d);
    const auto it = std::find(keys.begin(), keys.end(), key);
    if (it == keys.end()) {
      keys.push_back(key);
      families.push_back({d, 0});
    } else {
      ++families[static_cast<std::size_t>(it - keys.begin())].second;
    }
  }
  std::string out;
  int hidden = 0;
  for (std::size_t i = 0; i < families.size(); ++i) {
    if (i >= kMaxFamilies) {
      hidden += 1 + families[i].second;
      continue;
    }
    out += (out.empty() ? "" : "; ") + families[i].first;
    if (families[i].second > 0) out += fmt::format(" (+{} alike)", families[i].second);
  }
  if (hidden > 0) out += fmt::format("; and {} more rows (the written QP lists them all)", hidden);
  return out;
}

void MultiRobotQp::scatter() {
  const Eigen::VectorXd& x = solution_.x;
  for (int i = 0; i < world_.numEntities(); ++i) world_.entity(i).mutableQdd().setZero();
  for (Vector6d& w : wrenches_) w.setZero();
  for (const VariableBlock& b : layout_.blocks()) {
    if (b.kind == VariableBlock::Kind::Acceleration) {
      world_.entity(b.owner).mutableQdd() = x.segment(b.offset, b.size);
    } else {
      const ContactKinematics& k = world_.contactKinematics(b.owner);
      const auto lambda = x.segment(b.offset, b.size);
      wrenches_[static_cast<std::size_t>(b.owner)].noalias() = k.Gw * lambda;
      Matrix3Xd& pf = pointForces_[static_cast<std::size_t>(b.owner)];
      const int per = world_.contact(b.owner).generatorsPerPoint();
      for (int p = 0; p < pf.cols(); ++p)
        pf.col(p).noalias() = k.generators.middleCols(per * p, per) * lambda.segment(per * p, per);
    }
  }
  // Joint torques recovered from each entity's equation of motion.
  for (const VariableBlock& b : layout_.blocks()) {
    if (b.kind != VariableBlock::Kind::Acceleration) continue;
    Entity& e = world_.entity(b.owner);
    Eigen::VectorXd& tau = e.mutableTau();
    tau.noalias() = e.data().massMatrix() * e.qdd();
    tau += e.data().nonLinearEffects();
    for (const VariableBlock& f : layout_.blocks()) {
      if (f.kind != VariableBlock::Kind::ContactForce) continue;
      const Contact& c = world_.contact(f.owner);
      const ContactKinematics& k = world_.contactKinematics(f.owner);
      const auto lambda = x.segment(f.offset, f.size);
      if (c.entityA == b.owner) tau.noalias() -= k.JAtG * lambda;
      if (c.entityB == b.owner) tau.noalias() += k.JBtG * lambda;
    }
  }
}

void MultiRobotQp::integrate(double dt) {
  for (int i = 0; i < world_.numEntities(); ++i) {
    Entity& e = world_.entity(i);
    if (e.nv() > 0 && e.inQp()) e.integrateAccelerations(dt);
  }
  world_.setTime(world_.time() + dt);
}

}  // namespace mrqp
