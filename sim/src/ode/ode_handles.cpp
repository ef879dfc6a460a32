#include "ode_handles.hpp"

#include <mutex>

namespace mrqp::ode {

namespace {

// ODE keeps process-wide state (collision tables, thread data): several simulators may live
// at once, so initialization and closing follow the number of live references.
std::mutex& libraryMutex() {
  static std::mutex mutex;
  return mutex;
}
int& libraryCount() {
  static int count = 0;
  return count;
}

}  // namespace

LibraryRef::LibraryRef() {
  std::lock_guard<std::mutex> lock(libraryMutex());
  if (libraryCount()++ == 0) dInitODE2(0);
  // Per-thread data must exist on every thread that steps or collides; allocating again on
  // a thread that already has it is a no-op.
  dAllocateODEDataForThread(dAllocateMaskAll);
}

LibraryRef::~LibraryRef() {
  std::lock_guard<std::mutex> lock(libraryMutex());
  if (--libraryCount() == 0) dCloseODE();
}

}  // namespace mrqp::ode
