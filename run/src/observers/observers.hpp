#pragma once
// The standard observers of a run, one per file in this folder; addStandardObservers
// (standard.cpp) registers them in the order their checks and reports must come.

#include <memory>

#include "mrqp/run/run.hpp"
#include "mrqp/sim/renderer.hpp"
#include "mrqp/sim/simulator.hpp"

namespace mrqp::observers {

std::unique_ptr<RunObserver> makePushes();          ///< disturbances: pushes on bodies
std::unique_ptr<RunObserver> makeGrips();           ///< sim.grip spring-dampers
std::unique_ptr<RunObserver> makeTelemetry();       ///< telemetry sinks, every tick
std::unique_ptr<RunObserver> makeQpDumps();         ///< failed_qp.json, --dump-qp
std::unique_ptr<RunObserver> makeTorquePeaks();     ///< peak torques (and while holding)
std::unique_ptr<RunObserver> makeContactLoads();    ///< planned and simulated contact loads
std::unique_ptr<RunObserver> makeObjectTracking();  ///< plan of each object vs sensed
std::unique_ptr<RunObserver> makeTaskTracking();    ///< every task's error
std::unique_ptr<RunObserver> makeFalls();           ///< support margin, tilt, falls
std::unique_ptr<RunObserver> makeHeldObjects();     ///< objects that must not be dropped
std::unique_ptr<RunObserver> makeGrasps();          ///< grasp slip and drops
std::unique_ptr<RunObserver> makeSnapshots();       ///< PNG snapshots
std::unique_ptr<RunObserver> makeProgress();        ///< a progress line every second
std::unique_ptr<RunObserver> makeDemonstration();   ///< the demonstration's phases and end
std::unique_ptr<RunObserver> makeGoals();           ///< goals, judged on the simulated state
std::unique_ptr<RunObserver> makeReportSeries();    ///< the signals report.html draws
std::unique_ptr<RunObserver> makeVideo();           ///< video.mp4
std::unique_ptr<RunObserver> makeEstimators();      ///< estimators: objects' inertia

/// The force on world contact `contact`'s A link from its entity B, as the simulator measured
/// it in `reports` (world axes; zero when they do not touch).
Eigen::Vector3d sensedContactForce(Run& run, int contact,
                                   const std::vector<ContactReport>& reports);

/// The normal force the QP planned on world contact `contact`'s A surface (N, along its
/// inward normal; 0 when the tick's QP did not solve).
double plannedNormalForce(Run& run, int contact);
/// The normal force the simulator measured between that surface's link and entity B (N).
double sensedNormalForce(Run& run, int contact, const std::vector<ContactReport>& reports);
/// A task's error as the summary reports it: a pose task driving its orientation alone gives
/// its orientation error (rad), others their position's (m) or the whole error's norm.
double taskError(const Task& task);

/// The simulated scene as snapshots and the video draw it: every entity with visuals at its
/// simulated state, with contact forces above 1 N as arrows and the CoM over the support.
Scene simulatedScene(Run& run, bool forces, bool com);
/// The snapshots' camera (`snapshots.camera`) with an image of `width` x `height`.
Camera snapshotCamera(const SnapshotSettings& set, int width, int height);

/// Distance from `p` to the nearest surface of the robot at configuration `q` (m).
double distanceToRobot(const Model& robot, Data& data, const Eigen::VectorXd& q,
                       const Eigen::Vector3d& p);

}  // namespace mrqp::observers
