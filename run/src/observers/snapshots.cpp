// Snapshots (YAML `snapshots:`): the simulated scene rendered offscreen (OSMesa) at the
// configured times and at the end, with contact forces as arrows and the CoM over its
// support polygon, into <out>/snapshot_<t>s.png.

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

#include "mrqp/model/algorithms.hpp"
#include "mrqp/sim/renderer.hpp"
#include "mrqp/sim/simulator.hpp"
#include "observers.hpp"

namespace mrqp::observers {

Camera snapshotCamera(const SnapshotSettings& set, int width, int height) {
  Camera cam;
  cam.eye = set.eye;
  cam.target = set.target;
  cam.fovYDegrees = set.fovY;
  cam.width = width;
  cam.height = height;
  return cam;
}

Scene simulatedScene(Run& run, bool forces, bool com) {
  const World& w = run.world();
  Scene scene;
  for (int i = 0; i < w.numEntities(); ++i) {
    const int si = run.simIndex(i);
    if (si < 0 || w.entity(i).model().visuals().empty()) continue;
    Eigen::VectorXd q, v;
    run.sim().state(si, q, v);
    scene.entities.push_back({w.entity(i).modelPointer(), q, std::nullopt});
  }
  if (forces)
    for (const ContactReport& c : run.sim().contacts())
      if (c.force.norm() > 1.0)
        scene.arrows.push_back({c.point, c.force * 0.002, Eigen::Vector4d(1.0, 0.35, 0.1, 1.0)});
  if (com) {
    scene.com = centerOfMass(run.robotModel(), run.simData(), run.simQ());
    for (const auto& p : run.supportHull()) scene.supportPolygon.emplace_back(p.x(), p.y(), 0.0);
  }
  return scene;
}

namespace {

class Snapshots final : public RunObserver {
 public:
  void begin(Run& run) override {
    times_ = run.scenario().snapshots().times;
    const std::vector<double>& extra = run.options().extraSnapshots;
    times_.insert(times_.end(), extra.begin(), extra.end());
    std::sort(times_.begin(), times_.end());
  }

  void afterStep(Run& run) override {
    while (next_ < times_.size() && run.endTime() + 1e-9 >= times_[next_])
      render(run, times_[next_++]);
  }

  void end(Run& run, RunSummary& summary) override {
    if (!run.stopped()) render(run, summary.simulatedTime);
    // Times the run never reached are said, not silently skipped.
    if (run.options().snapshots && !run.options().out.empty() && next_ < times_.size())
      summary.events.push_back(fmt::format(
          "snapshots at {} s not rendered: the run ended at {:.3f} s",
          fmt::join(times_.begin() + static_cast<std::ptrdiff_t>(next_), times_.end(), ", "),
          summary.simulatedTime));
  }

 private:
  void render(Run& run, double t) {
    if (!run.options().snapshots || run.options().out.empty()) return;
    if (!renderer_) renderer_ = std::make_unique<Renderer>();
    const SnapshotSettings& set = run.scenario().snapshots();
    const Camera cam = snapshotCamera(set, set.width, set.height);
    const std::filesystem::path file = run.options().out / fmt::format("snapshot_{:06.2f}s.png", t);
    writePng(file, renderer_->render(simulatedScene(run, set.forces, set.com), cam));
    run.summary().snapshots.push_back(file.string());
  }

  std::vector<double> times_;
  std::size_t next_ = 0;
  std::unique_ptr<Renderer> renderer_;
};

}  // namespace

std::unique_ptr<RunObserver> makeSnapshots() {
  return std::make_unique<Snapshots>();
}

}  // namespace mrqp::observers
