#pragma once
// The sections of a scenario file, one binding each: what Scenario::load reads them with,
// and what scenarioSchema() is made of.

#include <optional>
#include <string>
#include <vector>

#include "mrqp/config/schema.hpp"
#include "mrqp/control/contact.hpp"
#include "mrqp/control/controller.hpp"
#include "mrqp/run/scenario.hpp"

namespace mrqp {

/// `robot:`.
struct RobotSection {
  std::string name = "robot";
  std::string module, urdf, surfaces;
  std::vector<std::string> packagePaths;
  bool strict = false;                   ///< Refuse what the URDF loader would warn about.
  std::string posture;                   ///< Empty: the module's default posture.
  std::map<std::string, double> joints;  ///< Joint -> position, over the posture.
  std::vector<std::string> stance{"LeftFoot", "RightFoot"};
  double friction = 0.8;
};

/// One entry of `contacts:` (and `setup.contacts_after:`).
struct ContactSection {
  std::string a, b;  ///< "entity/surface".
  double friction = 0.8;
  ContactKind kind = ContactKind::Auto;
  double minNormalForce = 0;
  std::string name;
};

/// `setup:`: QP-only settling before physics starts (its tasks and contacts_after are read
/// from the node by Scenario::runSetup).
struct SetupSection {
  double duration = 3.0;
  std::vector<std::string> frozen;
  double tolerance = 0.01;
};

/// The keys every object has (its kind's own keys come from the object-kind plugin).
struct ObjectSection {
  std::string kind;
  std::string on;  ///< "entity/surface" the object's Bottom rests on.
  double friction = 0.8;
  /// What the controller believes the object's mass and CoM are (the simulator always has
  /// the object's own); absent: the object's own.
  std::optional<double> controllerMass;
  Eigen::Vector3d controllerCom = Eigen::Vector3d::Zero();
};

const Binding<RobotSection>& robotBinding();
const Binding<ContactSection>& contactBinding();
const Binding<SimSettings>& simBinding();
const Binding<SetupSection>& setupBinding();
const Binding<Disturbance>& disturbanceBinding();
const Binding<SnapshotSettings>& snapshotsBinding();
const Binding<CheckSettings>& checksBinding();
const Binding<VideoSettings>& videoBinding();
const Binding<ReportSettings>& reportBinding();
/// `controller:` into ControllerOptions (solver, tasks and constraints are plugin sections
/// the loader creates).
const Binding<ControllerOptions>& controllerBinding();
const Binding<ObjectSection>& objectBinding();
/// One entry of `goals:`: exactly one of reach, holding, on, lifted, opened.
std::shared_ptr<const Schema> goalSchema();

/// The position and orientation keys of the robot and the objects: `position` ([x, y] or
/// [x, y, z], m), `rpy` (rad), `yaw` (rad, over rpy's); read with poseFrom().
std::vector<SchemaField> poseFields();
template <class T>
Binding<T>& addPoseFields(Binding<T>& b) {
  for (SchemaField& f : poseFields()) b.declare(std::move(f));
  return b;
}
/// The pose those keys give (`defaultPosition` for the coordinates not given).
SE3 poseFrom(const ConfigNode& node,
             const Eigen::Vector3d& defaultPosition = Eigen::Vector3d::Zero());
/// "entity/surface" of `n` as its two names; fails at `n` otherwise.
std::pair<std::string, std::string> splitRef(const ConfigNode& n);

}  // namespace mrqp
