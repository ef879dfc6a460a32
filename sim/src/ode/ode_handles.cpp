#include "ode_handles.hpp"

#include <array>
#include <cstdarg>
#include <cstdio>
#include <mutex>

#include "mrqp/error.hpp"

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

// ODE reports a broken invariant (a body's attitude that can no longer be normalized: the
// step diverged) through dDebug / dError, which abort the process once the handler returns.
// The handler throws instead: the step unwinds to the caller, which stops the run with the
// message (the simulator is not stepped again).
[[noreturn]] void throwOdeError(int code, const char* message, va_list args) {
  char text[512];
  std::vsnprintf(text, sizeof text, message, args);
  throw Error("simulator: ODE internal error " + std::to_string(code) + ": " + text +
              " (the simulation diverged)");
}

}  // namespace

LibraryRef::LibraryRef() {
  std::lock_guard<std::mutex> lock(libraryMutex());
  if (libraryCount()++ == 0) {
    dInitODE2(0);
    dSetDebugHandler(&throwOdeError);
    dSetErrorHandler(&throwOdeError);
  }
  // Per-thread data must exist on every thread that steps or collides; allocating again on
  // a thread that already has it is a no-op.
  dAllocateODEDataForThread(dAllocateMaskAll);
}

void LibraryRef::keepOpen(std::initializer_list<const void*> handles) {
  // Held in static storage for the life of the process: kept on purpose, not lost (and so not
  // a leak to LeakSanitizer, which checks after static destructors ran: the storage must be
  // trivially destructible). Past its size, worlds are still kept, only no longer listed.
  static std::array<const void*, 256> kept{};
  static std::size_t count = 0;
  std::lock_guard<std::mutex> lock(libraryMutex());
  for (const void* h : handles)
    if (count < kept.size()) kept[count++] = h;
  ++libraryCount();
}

LibraryRef::~LibraryRef() {
  std::lock_guard<std::mutex> lock(libraryMutex());
  if (--libraryCount() == 0) dCloseODE();
}

}  // namespace mrqp::ode
