#pragma once
/// @file
/// What a run reports every control tick, and the interface of telemetry sink plugins
/// (LCM live, LCM log file).

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "mrqp/control/estimator.hpp"
#include "mrqp/fsm/transition_record.hpp"
#include "mrqp/model/spatial.hpp"
#include "mrqp/qp/qp_problem.hpp"

namespace mrqp {

/// Sent once when a run starts: names and sizes that frames refer to by index.
struct TelemetryInfo {
  std::string scenario;  ///< Config file or scenario name.
  double dt = 0;         ///< Control period (s).
  struct EntityInfo {
    std::string name;
    std::string kind;  ///< robot, object, articulated, environment.
    int nq = 0, nv = 0;
    std::vector<std::string> dofNames;  ///< One per velocity index.
  };
  std::vector<EntityInfo> entities;
  int robot = 0;  ///< Index of the controlled robot in entities.
};

/// One control tick. Sizes follow TelemetryInfo; contact and task lists may change at
/// contact events (they carry their names).
struct TelemetryFrame {
  long tick = 0;
  double time = 0;      ///< Controller time (s).
  double demoTime = 0;  ///< Demonstration time being tracked (s); paused at contact events.
  struct EntityState {
    Eigen::VectorXd q, v, qdd, tau;
  };
  std::vector<EntityState> entities;
  struct ContactState {
    std::string name;
    Vector6d wrench = Vector6d::Zero();  ///< On A, world axes, about A's surface origin.
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    /// The force on A's link from entity B that the simulator measured in the last step
    /// (world axes), when `sensed`: planned and sensed side by side, every tick.
    bool sensed = false;
    Eigen::Vector3d sensedForce = Eigen::Vector3d::Zero();
  };
  std::vector<ContactState> contacts;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();           ///< Robot CoM.
  Eigen::Vector3d comReference = Eigen::Vector3d::Zero();  ///< What the CoM task tracks.
  Eigen::Vector3d multiCom = Eigen::Vector3d::Zero();      ///< Robot + carried objects.
  std::vector<Eigen::Vector2d> supportPolygon;             ///< Counter-clockwise, ground plane.
  struct TaskState {
    std::string name;
    Eigen::VectorXd error, errorSpeed;
  };
  std::vector<TaskState> tasks;
  /// What each estimator believes of its object (YAML `estimators:`).
  struct EstimateState {
    std::string object;
    InertiaEstimate estimate;
  };
  std::vector<EstimateState> estimates;
  std::string fsmState;                   ///< e.g. "tracking", "adding LeftHand/box".
  std::vector<std::string> transitions;   ///< FSM transitions during this tick (prose).
  std::vector<TransitionRecord> records;  ///< The same, structured.
  QpStatus solverStatus = QpStatus::Optimal;
  int solverIterations = 0;
  double solveSeconds = 0, tickSeconds = 0;
  Eigen::VectorXd jointTargets, jointVelocityTargets, jointTorques;  ///< Robot commands.
};

/// Where sinks may write files.
struct TelemetryContext {
  std::filesystem::path outputDirectory;  ///< The run's --out folder.
};

/// A telemetry sink plugin: receives the run's description, then every tick.
class TelemetrySink {
 public:
  virtual ~TelemetrySink() = default;
  virtual void begin(const TelemetryInfo& info) = 0;
  virtual void publish(const TelemetryFrame& frame) = 0;
  virtual void end() = 0;
  /// One line for the run's summary (e.g. "lcm udpm://239.255.76.67:7667 prefix MRQP_").
  virtual std::string describe() const = 0;
};

class World;
class MultiRobotQp;

/// The description of a run over `world`: every entity with its kind, sizes and DoF names
/// (in world order), `robot` as the controlled one.
TelemetryInfo describeRun(const World& world, int robot, double dt, std::string scenario);

/// Fills `frame` from the controller's last tick: tick, controller time, every entity's
/// state and solution, every contact's wrench and surface origin, the robot's CoM, the CoM
/// of the robot and the objects it touches, the CoM task's reference (the robot's CoM when
/// there is no CoM task), the robot's support polygon, every task's error and the solver
/// report. Call it after tick() and before integrate() so that states and kinematics are
/// those the QP solved for. Leaves demoTime, fsmState, transitions and the commands to the
/// caller. Reuses the frame's storage: no allocation once sizes are stable.
void captureTelemetry(const MultiRobotQp& qp, int robot, long tick, TelemetryFrame& frame);

}  // namespace mrqp
