#include "mrqp/fsm/link_tracking.hpp"

#include <algorithm>

#include "mrqp/fsm/fsm_context.hpp"
#include "mrqp/model/algorithms.hpp"

namespace mrqp {
namespace {

// Blends an offset transform towards identity: s = 0 keeps it, s = 1 removes it.
SE3 fade(const SE3& offset, double s) {
  const Eigen::Quaterniond q(offset.rotation());
  const Eigen::Quaterniond r = q.slerp(s, Eigen::Quaterniond::Identity());
  return SE3(r.toRotationMatrix(), (1 - s) * offset.translation());
}

}  // namespace

void LinkTracking::addBodies(FsmContext& ctx) {
  const std::vector<RetargetMap::BodyLink>& bodies = ctx.map.bodies();
  for (std::size_t i = 0; i < bodies.size(); ++i)
    bodies_.emplace_back(i, ctx.addTask<TransformTask>(
                                {.name = "body_" + bodies[i].frame,
                                 .entity = ctx.robotName(),
                                 .frame = bodies[i].frame,
                                 .weight = bodies[i].weight,
                                 .stiffness = ctx.options.tracking.stiffness,
                                 .components = TransformTaskConfig::Components::Orientation}));
}

void LinkTracking::set(FsmContext& ctx, const std::string& surface, bool on, double fade) {
  if (!on) {
    if (auto t = tasks_.find(surface); t != tasks_.end()) {
      ctx.fades.fadeOut(std::move(t->second), ctx.time, fade);
      tasks_.erase(t);
    }
    return;
  }
  if (!FsmContext::contains(ctx.map.tracked(), surface) || tasks_.count(surface)) return;
  const FsmTrackingOptions& o = ctx.options.tracking;
  const auto w = o.weights.find(surface);
  const double ow = o.orientationWeight;
  Vector6d dims;
  dims << 1, 1, 1, ow, ow, ow;
  tasks_.emplace(surface,
                 ctx.addTask<TransformTask>({.name = "track_" + surface,
                                             .entity = ctx.robotName(),
                                             .frame = surface,
                                             .weight = w != o.weights.end() ? w->second : o.weight,
                                             .stiffness = o.stiffness,
                                             .dimensions = dims}));
  Task& task = *tasks_.at(surface);
  ctx.fades.fadeIn(task, task.weight(), ctx.time, fade);
  // Start from where the surface is: the offset to the human reference fades out (free
  // links) or stays (links holding an object keep the grasp they have).
  offset_[surface] =
      ctx.map.target(surface, ctx.frame, ctx.demoTime).inverse() * ctx.robotSurfacePose(surface);
  since_[surface] = ctx.time;
}

void LinkTracking::markBreak(FsmContext& ctx, const std::string& surface) {
  breakPosition_[surface] = ctx.robotSurfacePose(surface).translation();
  excursion_[surface] = {0.0, 0.0};
}

void LinkTracking::shiftOffset(const std::string& surface, const SE3& extra) {
  offset_[surface] = offset_[surface] * extra;
}

void LinkTracking::update(FsmContext& ctx, bool moving, double dt) {
  const HumanFrame& frame = ctx.frame;
  const double speed = ctx.options.speed;
  const double h = std::max(dt * speed, 1e-4);
  for (const std::string& s : ctx.map.tracked()) {
    auto task = tasks_.find(s);
    if (task == tasks_.end()) continue;
    // Free links fade their start offset out in 1 s; links holding an object keep theirs.
    const double since = ctx.time - since_[s];
    const double fadeAmount =
        FsmContext::contains(ctx.e3, s) ? 0.0 : std::clamp(since / 1.0, 0.0, 1.0);
    const SE3 off = fade(offset_[s], fadeAmount);
    SE3 T = ctx.map.target(s, frame, ctx.demoTime) * off;
    Vector6d vel = Vector6d::Zero();
    if (moving) {
      const SE3 Ta = ctx.map.target(s, ctx.ahead, ctx.demoTime + h) * off;
      vel.head<3>() = (Ta.translation() - T.translation()) / h * speed;
      vel.tail<3>() = log3(Ta.rotation() * T.rotation().transpose()) / h * speed;
    }
    const bool free = FsmContext::contains(ctx.e2, s);
    if (auto b = breakPosition_.find(s); b != breakPosition_.end() && free) {
      const double floor = b->second.z() + ctx.options.tracking.clearance;
      if (T.translation().z() < floor) {
        T = SE3(T.rotation(), Eigen::Vector3d(T.translation().x(), T.translation().y(), floor));
        vel[2] = std::max(vel[2], 0.0);
      }
    }
    task->second->setTargetPose(T, vel, Vector6d::Zero());
    accumulate(s, *task->second);
    if (breakPosition_.count(s) && free) {
      const double dx = ctx.robotSurfacePose(s).translation().x() - breakPosition_[s].x();
      auto& [lo, hi] = excursion_[s];
      lo = std::min(lo, dx);
      hi = std::max(hi, dx);
    }
  }
  const Entity& robot = ctx.world.entity(ctx.robot);
  for (auto& [i, task] : bodies_) {
    // Orientation only: the position part of the target is where the frame is, so that the
    // reported error is the orientation's alone.
    const Eigen::Vector3d at =
        robot.data().framePlacement(robot.model().frameId(ctx.map.bodies()[i].frame)).translation();
    task->setTargetPose(SE3(ctx.map.bodyTarget(i, frame), at), Vector6d::Zero(), Vector6d::Zero());
  }
  if (!phases.empty()) phases.back().end = ctx.time;
}

void LinkTracking::accumulate(const std::string& surface, const TransformTask& task) {
  if (phases.empty() || task.error().size() < 3) return;
  auto& tr = phases.back().tracking;
  auto it = std::find_if(tr.begin(), tr.end(),
                         [&](const FsmPhase::LinkError& l) { return l.surface == surface; });
  if (it == tr.end()) {
    tr.push_back({surface, 0, 0, 0});
    it = tr.end() - 1;
  }
  const double err = task.error().head<3>().norm();
  it->rms += err * err;
  it->max = std::max(it->max, err);
  ++it->samples;
}

std::pair<double, double> LinkTracking::freeExcursionX(const std::string& surface) const {
  auto it = excursion_.find(surface);
  return it == excursion_.end() ? std::pair<double, double>{0, 0} : it->second;
}

}  // namespace mrqp
