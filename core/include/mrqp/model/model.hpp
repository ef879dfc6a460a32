#pragma once
/// @file
/// The immutable multibody model: kinematic tree, inertias, limits, frames, surfaces and
/// geometry. Built once (from URDF or in code through ModelBuilder) and shared read-only.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mrqp/model/spatial.hpp"

namespace mrqp {

/// Joint kinds after loading. Revolute and prismatic joints along a frame axis get their
/// own kind so that the algorithms can skip the general axis arithmetic.
enum class JointType : std::uint8_t {
  Universe,   ///< Body 0: the fixed world of this model (no joint).
  FreeFlyer,  ///< Floating base: q = [x y z qx qy qz qw], v = body twist [v; w] (nq = 7, nv = 6).
  RevoluteX,
  RevoluteY,
  RevoluteZ,
  Revolute,  ///< About an arbitrary unit axis.
  PrismaticX,
  PrismaticY,
  PrismaticZ,
  Prismatic,  ///< Along an arbitrary unit axis.
};

/// Whether a joint type rotates (revolute family).
inline bool isRevolute(JointType t) {
  return t == JointType::RevoluteX || t == JointType::RevoluteY || t == JointType::RevoluteZ ||
         t == JointType::Revolute;
}
/// Whether a joint type translates (prismatic family).
inline bool isPrismatic(JointType t) {
  return t == JointType::PrismaticX || t == JointType::PrismaticY || t == JointType::PrismaticZ ||
         t == JointType::Prismatic;
}

/// A moving body: one joint and every link rigidly attached after it (fixed joints merged).
struct Body {
  std::string name;       ///< The link the joint moves (first link of the merged group).
  std::string jointName;  ///< Joint name ("" for the universe, "root" for a free flyer).
  int parent = -1;        ///< Parent body index (bodies are ordered parents first).
  JointType jointType = JointType::Universe;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< Unit joint axis in the joint frame.
  SE3 jointPlacement;       ///< Joint frame in the parent body frame at q = 0.
  int idxQ = 0;             ///< First configuration index.
  int idxV = 0;             ///< First velocity index.
  int nq = 0;               ///< Configuration size of the joint.
  int nv = 0;               ///< Velocity size of the joint.
  bool continuous = false;  ///< A revolute joint without position limits.
  Inertia inertia;          ///< Inertia of the merged links, in the body frame.
};

/// What a frame stands for.
enum class FrameKind : std::uint8_t { Link, Surface };

/// A named frame rigidly attached to a body.
struct Frame {
  std::string name;
  int body = 0;   ///< Body the frame moves with.
  SE3 placement;  ///< Frame in the body frame.
  FrameKind kind = FrameKind::Link;
  std::string link;  ///< The URDF link carrying it (its own name for link frames).
};

/// A contact surface: a frame whose z axis is the outward normal, and contact points in it.
struct Surface {
  /// A rectangle in the frame's xy plane, or an explicit point set (grippers).
  enum class Shape : std::uint8_t { Planar, Points };
  std::string name;
  std::string link;  ///< URDF link the surface is declared on.
  int frame = -1;    ///< Index of the surface's own frame.
  Shape shape = Shape::Planar;
  Eigen::Vector2d size = Eigen::Vector2d::Zero();  ///< Planar: full length (x) and width (y).
  std::vector<Eigen::Vector3d> points;             ///< Contact points in the surface frame.
};

/// Visual or collision geometry attached to a link.
struct Geometry {
  /// Primitive kind; meshes are loaded by the renderer through assimp.
  enum class Shape : std::uint8_t { Box, Cylinder, Sphere, Mesh };
  Shape shape = Shape::Box;
  std::string link;                                 ///< Owning link.
  int frame = -1;                                   ///< Frame of that link.
  SE3 origin;                                       ///< Geometry frame in the link frame.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();   ///< Box: full side lengths.
  double radius = 0;                                ///< Cylinder, sphere.
  double length = 0;                                ///< Cylinder (along its z axis).
  std::string meshUri;                              ///< Mesh: the URI as written in the model.
  std::string meshFile;                             ///< Mesh: the resolved file on disk.
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  ///< Mesh scale.
  Eigen::Vector4d rgba = Eigen::Vector4d(0.7, 0.7, 0.7, 1.0);  ///< Colour (visuals).
  bool hasColor = false;  ///< Whether rgba came from the model.
};

/// An immutable multibody model. Body 0 is the model's fixed world ("universe"); a floating
/// base is body 1 with a FreeFlyer joint. Configuration `q` has size nq, velocity nv.
class Model {
 public:
  Model();

  const std::string& name() const { return name_; }
  /// The file the model was loaded from ("" when built in code).
  const std::string& sourceFile() const { return sourceFile_; }
  /// What the loader accepted but said (e.g. an inertia off the triangle inequality within
  /// tolerance), one sentence each naming the file and the link; empty for a clean model.
  const std::vector<std::string>& loadWarnings() const { return loadWarnings_; }
  int nq() const { return nq_; }
  int nv() const { return nv_; }
  /// Number of bodies including the universe.
  int numBodies() const { return static_cast<int>(bodies_.size()); }
  bool hasFloatingBase() const { return floating_; }
  const std::vector<Body>& bodies() const { return bodies_; }
  const Body& body(int i) const { return bodies_[static_cast<std::size_t>(i)]; }
  /// Body index of the link `name` (merged links map to their body).
  std::optional<int> findBodyOfLink(std::string_view link) const;
  /// Body index of the joint `name`.
  std::optional<int> findJoint(std::string_view joint) const;
  /// Body index of the joint `name`; throws ModelError listing the joints when absent.
  int jointId(std::string_view joint) const;

  const std::vector<Frame>& frames() const { return frames_; }
  const Frame& frame(int i) const { return frames_[static_cast<std::size_t>(i)]; }
  std::optional<int> findFrame(std::string_view name) const;
  /// Index of frame `name` (link or surface); throws ModelError listing candidates.
  int frameId(std::string_view name) const;

  const std::vector<Surface>& surfaces() const { return surfaces_; }
  std::optional<int> findSurface(std::string_view name) const;
  /// Index of surface `name`; throws ModelError listing the surfaces when absent.
  int surfaceId(std::string_view name) const;
  const Surface& surface(int i) const { return surfaces_[static_cast<std::size_t>(i)]; }

  const std::vector<Geometry>& visuals() const { return visuals_; }
  const std::vector<Geometry>& collisions() const { return collisions_; }

  /// Joint position limits (size nq; ±inf for the free flyer and continuous joints).
  const Eigen::VectorXd& lowerPositionLimit() const { return lowerPosition_; }
  const Eigen::VectorXd& upperPositionLimit() const { return upperPosition_; }
  /// Joint velocity and effort limits (size nv; inf for the free flyer).
  const Eigen::VectorXd& velocityLimit() const { return velocityLimit_; }
  const Eigen::VectorXd& effortLimit() const { return effortLimit_; }
  /// Viscous joint damping from the model (size nv).
  const Eigen::VectorXd& damping() const { return damping_; }
  /// Body owning velocity index `iv`.
  int dofBody(int iv) const { return dofBody_[static_cast<std::size_t>(iv)]; }
  /// Name of velocity index `iv`: the joint name, or "root.vx" ... "root.wz" for the base.
  const std::string& dofName(int iv) const { return dofNames_[static_cast<std::size_t>(iv)]; }
  /// Index of the first actuated velocity (6 with a floating base, else 0).
  int firstActuatedDof() const { return floating_ ? 6 : 0; }

  /// Velocity indices on the path from the root to `body` (increasing).
  const std::vector<int>& supportDofs(int body) const {
    return supportDofs_[static_cast<std::size_t>(body)];
  }
  /// Named joint configurations (e.g. "half_sitting"), by joint name.
  const std::map<std::string, std::map<std::string, double>>& postures() const { return postures_; }

  /// Total mass of all bodies (the universe's own links included).
  double totalMass() const { return totalMass_; }
  /// Gravity acceleration in the world frame (default (0, 0, -9.81)).
  const Eigen::Vector3d& gravity() const { return gravity_; }
  /// The reference configuration: identity base, joints at 0 clamped into their limits.
  const Eigen::VectorXd& neutralConfiguration() const { return neutral_; }
  /// Neutral configuration with the named posture's joint values applied.
  Eigen::VectorXd postureConfiguration(std::string_view posture) const;

  /// A copy whose root sits at `placement` in the world: for a fixed base the children of
  /// the universe move, for a floating base only the neutral configuration does.
  Model placedAt(const SE3& placement) const;
  /// A copy with the named postures replaced; throws ModelError on an unknown joint.
  Model withPostures(std::map<std::string, std::map<std::string, double>> postures) const;
  /// A copy whose body `body` (not the universe) has inertia `inertia`: what a controller
  /// believes of an object whose true mass it is not told (`controller_mass`).
  Model withBodyInertia(int body, const Inertia& inertia) const;
  /// Sets body `body`'s inertia in place, without allocation. Only for the owner of a copy
  /// nobody else holds yet (an estimator's spare model, published afterwards with
  /// Entity::setModel): everyone else sees a Model as immutable. Throws ModelError for the
  /// universe, an index out of range or a non-finite or negative mass.
  void setBodyInertia(int body, const Inertia& inertia);

 private:
  friend class ModelBuilder;
  void finalize();

  std::string name_;
  std::string sourceFile_;
  std::vector<std::string> loadWarnings_;
  int nq_ = 0;
  int nv_ = 0;
  bool floating_ = false;
  std::vector<Body> bodies_;
  std::vector<Frame> frames_;
  std::vector<Surface> surfaces_;
  std::vector<Geometry> visuals_;
  std::vector<Geometry> collisions_;
  Eigen::VectorXd lowerPosition_, upperPosition_, velocityLimit_, effortLimit_, damping_;
  std::vector<int> dofBody_;
  std::vector<std::string> dofNames_;
  std::vector<std::vector<int>> supportDofs_;
  std::map<std::string, std::map<std::string, double>> postures_;
  double totalMass_ = 0;
  Eigen::Vector3d gravity_;
  Eigen::VectorXd neutral_;
  SE3 basePlacement_;
};

/// Kinds of joint accepted by ModelBuilder::addLink (URDF names).
enum class JointKind : std::uint8_t { Revolute, Continuous, Prismatic, Fixed };

/// Joint between a parent link and a new child link, as in a URDF `<joint>`.
struct JointSpec {
  std::string name;
  JointKind kind = JointKind::Fixed;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  ///< In the joint frame.
  SE3 origin;                                       ///< Joint frame in the parent link frame.
  double lower = -kInfinity;  ///< Position limits (ignored for continuous and fixed).
  double upper = kInfinity;
  double velocity = kInfinity;  ///< Velocity limit.
  double effort = kInfinity;    ///< Effort limit.
  double damping = 0;           ///< Viscous damping.
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();
};

/// Builds a Model link by link, merging links on fixed joints into their parent body.
/// Used by the URDF loader and by the code that makes the project's objects.
class ModelBuilder {
 public:
  explicit ModelBuilder(std::string name);

  /// Starts the tree with its root link, floating (free flyer) or fixed to the world.
  ModelBuilder& setRoot(const std::string& link, const Inertia& inertia, bool floating);
  /// Adds `link` below `parentLink` (which must exist) through `joint`.
  ModelBuilder& addLink(const std::string& link, const std::string& parentLink,
                        const JointSpec& joint, const Inertia& inertia);
  /// Adds a contact surface; `surface.link` must exist. `placement` is the surface frame in
  /// the link frame. Planar surfaces get their four corners as points.
  ModelBuilder& addSurface(Surface surface, const SE3& placement);
  /// Adds visual geometry; `geometry.link` must exist.
  ModelBuilder& addVisual(Geometry geometry);
  /// Adds collision geometry; `geometry.link` must exist.
  ModelBuilder& addCollision(Geometry geometry);
  /// Records a named posture (joint name → value); unknown joints are rejected at build().
  ModelBuilder& addPosture(const std::string& name, std::map<std::string, double> joints);
  ModelBuilder& setGravity(const Eigen::Vector3d& gravity);
  ModelBuilder& setSourceFile(std::string file);
  /// Records a loader warning (Model::loadWarnings).
  ModelBuilder& addWarning(std::string warning);
  /// Whether `link` has been added.
  bool hasLink(const std::string& link) const;
  /// Names of the links added so far (for messages).
  std::vector<std::string> linkNames() const;

  /// Finishes the model. Throws ModelError when a posture names an unknown joint.
  Model build();

 private:
  Model model_;
  bool hasRoot_ = false;
  std::vector<std::pair<int, JointSpec>> limits_;  // body index, joint as specified
};

}  // namespace mrqp
