#pragma once
/// @file
/// The project's own parametric objects: box, bag, door, table, ground. Each is a Model
/// with visual and collision geometry and named contact surfaces (z = outward normal).
///
/// Surfaces: box `Left` (+y face), `Right` (−y), `Front` (−x, the face a robot standing on
/// the −x side sees), `Rear` (+x), `Top`, `Bottom`; bag `Handle` (grip points), `Bottom`;
/// door `Handle` (grip points on a vertical bar, normal towards the hinge), `Panel` (the leaf's
/// face on the −x side); table `Top`; ground `Ground`.

#include <Eigen/Core>
#include <string>

#include "mrqp/model/model.hpp"

namespace mrqp {

/// A free-floating box of uniform density.
struct BoxParams {
  Eigen::Vector3d size{0.30, 0.30, 0.25};  ///< Full side lengths (m).
  double mass = 0.35;                      ///< kg.
  Eigen::Vector4d rgba{0.72, 0.52, 0.30, 1.0};
  /// Where on its side faces the box is gripped: the Left and Right surfaces are centred this
  /// far from each face's centre along the box's x and z (m), and shrunk to stay on the face.
  /// Zero: the faces' centres (a hand closing in on a surface goes to its centre).
  Eigen::Vector2d gripOffset{0.0, 0.0};
  /// Centre of mass from the box's centre (a box loaded off-centre; its rotational inertia
  /// about that point stays the uniform box's).
  Eigen::Vector3d comOffset{0.0, 0.0, 0.0};
};
Model makeBox(const std::string& name, const BoxParams& params);

/// A free-floating bag: a soft-looking body with a rigid handle bar on top.
struct BagParams {
  Eigen::Vector3d size{0.30, 0.14, 0.24};  ///< Body (m).
  double mass = 1.0;
  double handleHeight = 0.10;  ///< Handle bar above the body top (m).
  Eigen::Vector4d rgba{0.20, 0.35, 0.55, 1.0};
};
Model makeBag(const std::string& name, const BagParams& params);

/// A door: fixed frame, a leaf on a vertical hinge, a handle bar on the leaf. The hinge is
/// the model's z axis through its origin; the closed leaf extends along +y (hinge on the
/// left seen from −x) or −y, and opens towards −x for positive angles.
struct DoorParams {
  double width = 0.9, height = 2.0, thickness = 0.04;  ///< Leaf (m).
  double mass = 8.0;                                   ///< Leaf mass (kg).
  double handleHeight = 1.0;                           ///< Above the floor (m).
  double handleInset = 0.1;                            ///< From the leaf's free edge (m).
  bool hingeOnLeft = true;
  /// Where `Handle` is: on the bar's hinge side (the default), or on its free-edge side,
  /// normal towards the free edge, as in demos/door_open.scene.yaml: a palm there pushes
  /// towards the hinge and fingers curled behind the bar pull the leaf open.
  bool gripFromFreeEdge = false;
  double maxOpening = 1.8;  ///< Hinge range [0, maxOpening] (rad).
  Eigen::Vector4d rgba{0.85, 0.80, 0.70, 1.0};
};
Model makeDoor(const std::string& name, const DoorParams& params);

/// A static table: top and four legs, its origin on the floor under the top's centre.
struct TableParams {
  Eigen::Vector2d topSize{0.8, 1.2};  ///< Along x, y (m).
  double height = 0.75;               ///< Of the top surface (m).
  double thickness = 0.04;
  Eigen::Vector4d rgba{0.55, 0.42, 0.30, 1.0};
};
Model makeTable(const std::string& name, const TableParams& params);

/// The ground: a fixed, massless model whose `Ground` surface is the plane z = 0.
Model makeGround(const std::string& name = "ground");

}  // namespace mrqp
