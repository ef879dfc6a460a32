#pragma once
// Private to the Bullet backend: a core Model turned into a btMultiBody.
//
// Frames. mrqp puts each body's frame at its joint (child frame = joint frame moved by q)
// and keeps any inertia in it; Bullet puts each link's frame at the link's centre of mass
// with axes along the principal axes of inertia (the inertia must be diagonal there). So
// each body gets a fixed placement `bodyToLink` of its Bullet link frame in its body frame,
// and every conversion goes through it: link = body * bodyToLink.

#include <memory>
#include <vector>

#include "bullet_includes.hpp"
#include "mrqp/model/model.hpp"

namespace mrqp::bullet {

/// Smallest mass and principal moment given to a Bullet link: a massless body (an
/// intermediate link between two joints) would make Bullet's articulated inertia singular.
inline constexpr double kMinLinkMass = 1e-4;
inline constexpr double kMinLinkMoment = 1e-8;

/// A body inertia in Bullet's form: its principal frame (origin at the centre of mass, a
/// proper rotation to the principal axes) in the body frame, the mass and the moments.
struct PrincipalInertia {
  SE3 frame;
  double mass = 0;
  Eigen::Vector3d moments = Eigen::Vector3d::Zero();
};
/// Diagonalizes `inertia` (keeping the body's own axes when it is already diagonal) and
/// clamps mass and moments to the minima above.
PrincipalInertia principalInertia(const Inertia& inertia);

/// Which Bullet link carries which Model body, and where its frame is.
struct BodyMap {
  static constexpr int kWorld = -2;  ///< linkOfBody value of a floating model's universe.
  bool floating = false;
  std::vector<int> linkOfBody;  ///< Bullet link per Model body: -1 the base, kWorld none.
  std::vector<int> bodyOfLink;  ///< Model body per Bullet link (index 0 = link 0).
  std::vector<SE3> bodyToLink;  ///< Bullet link frame in the Model body frame, per body.
  int baseBody() const { return floating ? 1 : 0; }
  /// Model body of Bullet link `link` (-1: the base).
  int bodyOf(int link) const {
    return link < 0 ? baseBody() : bodyOfLink[static_cast<std::size_t>(link)];
  }
};

/// The mapping of `model` (a fixed base on body 0, or a free flyer on body 1 whose subtree
/// is everything else; throws ModelError for anything else).
BodyMap mapBodies(const Model& model);

/// A finalized btMultiBody of `model` in Bullet's conventions (no damping, no sleeping,
/// gyroscopic term on, no self-collision), every joint at 0.
std::unique_ptr<btMultiBody> buildMultiBody(const Model& model, const BodyMap& map);

}  // namespace mrqp::bullet
