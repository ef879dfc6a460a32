#pragma once
/// @file
/// RAII ownership of the ODE library and of its world, space and joint-group objects.

#include <ode/ode.h>

#include <initializer_list>
#include <memory>

namespace mrqp::ode {

/// Holds one reference on the ODE library: the first reference initializes it
/// (dInitODE2), the last one closes it (dCloseODE). Thread-safe; not copyable.
class LibraryRef {
 public:
  LibraryRef();
  ~LibraryRef();
  LibraryRef(const LibraryRef&) = delete;
  LibraryRef& operator=(const LibraryRef&) = delete;
  /// Keeps the library open for the rest of the process, and `handles` (a world that
  /// diverged mid-step, its space and joint group) with it: they cannot be destroyed (ODE's
  /// checks would abort), so they are kept until the process ends.
  static void keepOpen(std::initializer_list<const void*> handles);
};

/// Destroys a world (and with it its bodies and non-group joints).
struct WorldDeleter {
  void operator()(dxWorld* world) const { dWorldDestroy(world); }
};
/// Destroys a space (and, with cleanup on, the geoms it holds).
struct SpaceDeleter {
  void operator()(dxSpace* space) const { dSpaceDestroy(space); }
};
/// Destroys a joint group and the joints in it.
struct JointGroupDeleter {
  void operator()(dxJointGroup* group) const { dJointGroupDestroy(group); }
};

/// An owned dWorldID.
using WorldHandle = std::unique_ptr<dxWorld, WorldDeleter>;
/// An owned dSpaceID.
using SpaceHandle = std::unique_ptr<dxSpace, SpaceDeleter>;
/// An owned dJointGroupID.
using JointGroupHandle = std::unique_ptr<dxJointGroup, JointGroupDeleter>;

}  // namespace mrqp::ode
