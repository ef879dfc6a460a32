#include "mrqp/model/objects.hpp"

#include <cmath>
#include <numbers>

namespace mrqp {
namespace {

Geometry boxGeometry(const std::string& link, const Eigen::Vector3d& size, const SE3& origin,
                     const Eigen::Vector4d& rgba) {
  Geometry g;
  g.shape = Geometry::Shape::Box;
  g.link = link;
  g.size = size;
  g.origin = origin;
  g.rgba = rgba;
  g.hasColor = true;
  return g;
}

Geometry cylinderGeometry(const std::string& link, double radius, double length, const SE3& origin,
                          const Eigen::Vector4d& rgba) {
  Geometry g;
  g.shape = Geometry::Shape::Cylinder;
  g.link = link;
  g.radius = radius;
  g.length = length;
  g.origin = origin;
  g.rgba = rgba;
  g.hasColor = true;
  return g;
}

void addBoth(ModelBuilder& b, const Geometry& g) {
  b.addVisual(g);
  b.addCollision(g);
}

Surface planar(const std::string& name, const std::string& link, double lx, double ly) {
  Surface s;
  s.name = name;
  s.link = link;
  s.shape = Surface::Shape::Planar;
  s.size = Eigen::Vector2d(lx, ly);
  return s;
}

// A frame at `p` whose z axis is `normal` and whose x axis is `xAxis`.
SE3 faceFrame(const Eigen::Vector3d& p, const Eigen::Vector3d& normal,
              const Eigen::Vector3d& xAxis) {
  Eigen::Matrix3d R;
  R.col(0) = xAxis;
  R.col(2) = normal;
  R.col(1) = normal.cross(xAxis);
  return SE3(R, p);
}

// The six face surfaces of a box of `size` centred at the link origin.
// `grip` moves the Left and Right surfaces within their faces (along x and z), shrunk to stay
// on them.
void addBoxFaces(ModelBuilder& b, const std::string& link, const Eigen::Vector3d& size,
                 const Eigen::Vector3d& centre, bool top = true,
                 const Eigen::Vector2d& grip = Eigen::Vector2d::Zero()) {
  const Eigen::Vector3d h = size / 2;
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(),
                        Z = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d g = grip.x() * X + grip.y() * Z;
  const double gx = size.x() - 2 * std::abs(grip.x()), gz = size.z() - 2 * std::abs(grip.y());
  b.addSurface(planar("Left", link, gx, gz), faceFrame(centre + h.y() * Y + g, Y, X));
  b.addSurface(planar("Right", link, gx, gz), faceFrame(centre - h.y() * Y + g, -Y, X));
  b.addSurface(planar("Front", link, size.y(), size.z()), faceFrame(centre - h.x() * X, -X, Y));
  b.addSurface(planar("Rear", link, size.y(), size.z()), faceFrame(centre + h.x() * X, X, Y));
  if (top)
    b.addSurface(planar("Top", link, size.x(), size.y()), faceFrame(centre + h.z() * Z, Z, X));
  b.addSurface(planar("Bottom", link, size.x(), size.y()), faceFrame(centre - h.z() * Z, -Z, X));
}

}  // namespace

Model makeBox(const std::string& name, const BoxParams& p) {
  ModelBuilder b(name);
  const Inertia uniform = Inertia::box(p.mass, p.size);
  b.setRoot(name, Inertia(p.mass, p.comOffset, uniform.inertiaAboutCom()), true);
  addBoth(b, boxGeometry(name, p.size, SE3(), p.rgba));
  addBoxFaces(b, name, p.size, Eigen::Vector3d::Zero(), true, p.gripOffset);
  return b.build();
}

Model makeBag(const std::string& name, const BagParams& p) {
  ModelBuilder b(name);
  b.setRoot(name, Inertia::box(p.mass, p.size), true);
  addBoth(b, boxGeometry(name, p.size, SE3(), p.rgba));
  const Eigen::Vector4d strap(0.12, 0.12, 0.14, 1.0);
  const double top = p.size.z() / 2, bar = p.size.x() * 0.5, r = 0.012;
  // Two straps and a bar, rigid: the bar is where a gripper holds the bag.
  for (double sx : {-1.0, 1.0})
    b.addVisual(cylinderGeometry(name, r * 0.8, p.handleHeight,
                                 SE3(Eigen::Matrix3d::Identity(),
                                     Eigen::Vector3d(sx * bar / 2, 0, top + p.handleHeight / 2)),
                                 strap));
  const Eigen::Matrix3d alongX =
      Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  addBoth(b, cylinderGeometry(name, r, bar,
                              SE3(alongX, Eigen::Vector3d(0, 0, top + p.handleHeight)), strap));
  Surface handle;
  handle.name = "Handle";
  handle.link = name;
  handle.shape = Surface::Shape::Points;
  handle.points = {{0.03, 0.0, 0.0}, {-0.03, 0.0, 0.0}, {0.03, 0.01, 0.0}, {-0.03, 0.01, 0.0}};
  // Gripped from above: the surface's normal points up out of the bar.
  b.addSurface(handle, faceFrame(Eigen::Vector3d(0, 0, top + p.handleHeight + r),
                                 Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()));
  b.addSurface(
      planar("Bottom", name, p.size.x(), p.size.y()),
      faceFrame(Eigen::Vector3d(0, 0, -top), -Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()));
  return b.build();
}

Model makeDoor(const std::string& name, const DoorParams& p) {
  ModelBuilder b(name);
  const std::string frame = name + "_frame", leaf = name + "_leaf";
  b.setRoot(frame, Inertia::zero(), false);
  const double side = p.hingeOnLeft ? 1.0 : -1.0;
  const Eigen::Vector4d post(0.35, 0.33, 0.30, 1.0);
  // Posts on both sides of the opening and a lintel; static, they only collide.
  for (double y : {-0.04 * side, (p.width + 0.04) * side})
    addBoth(b, boxGeometry(
                   frame, Eigen::Vector3d(0.08, 0.06, p.height + 0.05),
                   SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, y, (p.height + 0.05) / 2)),
                   post));
  JointSpec hinge;
  hinge.name = name + "_hinge";
  hinge.kind = JointKind::Revolute;
  // Positive angles swing the free edge towards −x, towards a robot standing there.
  hinge.axis = Eigen::Vector3d(0, 0, side);
  hinge.lower = 0;
  hinge.upper = p.maxOpening;
  hinge.velocity = 5;
  hinge.effort = 1000;
  const Eigen::Vector3d leafSize(p.thickness, p.width, p.height);
  const Eigen::Vector3d leafCentre(0, side * p.width / 2, p.height / 2 + 0.005);
  Inertia inertia = Inertia::box(p.mass, leafSize);
  b.addLink(leaf, frame, hinge, Inertia(p.mass, leafCentre, inertia.inertiaAboutCom()));
  addBoth(b, boxGeometry(leaf, leafSize, SE3(Eigen::Matrix3d::Identity(), leafCentre), p.rgba));
  // The handle: a vertical bar standing off the −x face, gripped from the hinge side.
  const double hy = side * (p.width - p.handleInset), hz = p.handleHeight, standoff = 0.06,
               r = 0.012;
  const Eigen::Vector4d metal(0.75, 0.75, 0.78, 1.0);
  const Eigen::Vector3d barCentre(-p.thickness / 2 - standoff, hy, hz);
  addBoth(b, cylinderGeometry(leaf, r, 0.22, SE3(Eigen::Matrix3d::Identity(), barCentre), metal));
  for (double dz : {-0.08, 0.08})
    b.addVisual(boxGeometry(leaf, Eigen::Vector3d(standoff, 0.015, 0.015),
                            SE3(Eigen::Matrix3d::Identity(),
                                Eigen::Vector3d(-p.thickness / 2 - standoff / 2, hy, hz + dz)),
                            metal));
  Surface handle;
  handle.name = "Handle";
  handle.link = leaf;
  handle.shape = Surface::Shape::Points;
  handle.points = {{0.04, 0.0, 0.0}, {-0.04, 0.0, 0.0}, {0.04, 0.008, 0.0}, {-0.04, 0.008, 0.0}};
  // Normal towards the side a hand wraps the bar from (the hinge's unless asked otherwise);
  // x along the bar.
  const Eigen::Vector3d towardGrip(0, p.gripFromFreeEdge ? side : -side, 0);
  b.addSurface(handle, faceFrame(barCentre + r * towardGrip, towardGrip, Eigen::Vector3d::UnitZ()));
  b.addSurface(planar("Panel", leaf, p.width * 0.8, p.height * 0.8),
               faceFrame(leafCentre - Eigen::Vector3d(p.thickness / 2, 0, 0),
                         -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()));
  return b.build();
}

Model makeTable(const std::string& name, const TableParams& p) {
  ModelBuilder b(name);
  b.setRoot(name, Inertia::zero(), false);
  const double topZ = p.height - p.thickness / 2;
  addBoth(b, boxGeometry(name, Eigen::Vector3d(p.topSize.x(), p.topSize.y(), p.thickness),
                         SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, topZ)), p.rgba));
  const double legH = p.height - p.thickness, inset = 0.06;
  for (double sx : {-1.0, 1.0})
    for (double sy : {-1.0, 1.0})
      addBoth(b, boxGeometry(name, Eigen::Vector3d(0.05, 0.05, legH),
                             SE3(Eigen::Matrix3d::Identity(),
                                 Eigen::Vector3d(sx * (p.topSize.x() / 2 - inset),
                                                 sy * (p.topSize.y() / 2 - inset), legH / 2)),
                             p.rgba * 0.8 + Eigen::Vector4d(0, 0, 0, 0.2)));
  b.addSurface(planar("Top", name, p.topSize.x(), p.topSize.y()),
               faceFrame(Eigen::Vector3d(0, 0, p.height), Eigen::Vector3d::UnitZ(),
                         Eigen::Vector3d::UnitX()));
  return b.build();
}

Model makeGround(const std::string& name) {
  ModelBuilder b(name);
  b.setRoot(name, Inertia::zero(), false);
  b.addSurface(planar("Ground", name, 100.0, 100.0), SE3());
  return b.build();
}

}  // namespace mrqp
