#include "observers.hpp"

namespace mrqp {

void addStandardObservers(Run& run) {
  using namespace observers;
  // Pushes and grips act on the simulator; telemetry and dumps watch the QP. The checks after
  // each step come in the order a run's reason is decided: a fall (which wins over what led
  // to it), then a dropped object, then a slipped grasp. At the end, the demonstration's
  // report may still fail the run, and goals are judged last, knowing whether it failed.
  for (auto make : {makePushes, makeGrips, makeEstimators, makeTelemetry, makeQpDumps,
                    makeTorquePeaks, makeContactLoads, makeObjectTracking, makeTaskTracking,
                    makeFalls, makeHeldObjects, makeGrasps, makeSnapshots, makeVideo,
                    makeReportSeries, makeProgress, makeDemonstration, makeGoals})
    run.add(make());
}

}  // namespace mrqp
