#include "allocation_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> gAllocations{0};
std::atomic<bool> gCounting{false};

void countAllocation() {
  if (gCounting.load(std::memory_order_relaxed))
    gAllocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

#if defined(MRQP_SANITIZE)
// Under AddressSanitizer the allocator is the sanitizer's: replacing malloc or operator new
// would hand it blocks it did not make (the test binaries crashed while it loaded). Its
// allocation hook sees every malloc, calloc, realloc and operator new instead.
// Declared here: GCC's runtime exports it, but Debian ships its header only with clang.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*mallocHook)(const volatile void*,
                                                                            std::size_t),
                                                         void (*freeHook)(const volatile void*));
namespace {
void onMalloc(const volatile void*, std::size_t) {
  countAllocation();
}
void onFree(const volatile void*) {}
[[maybe_unused]] const int gHooksInstalled =
    __sanitizer_install_malloc_and_free_hooks(&onMalloc, &onFree);
}  // namespace
#elif defined(__GLIBC__)
// Eigen and SuiteSparse call malloc directly: without these their allocations go unseen.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* ptr, std::size_t size);
void* malloc(std::size_t size) noexcept {
  countAllocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  countAllocation();
  return __libc_calloc(count, size);
}
void* realloc(void* ptr, std::size_t size) noexcept {
  countAllocation();
  return __libc_realloc(ptr, size);
}
}
namespace {
// operator new goes through the malloc above and is counted there.
void countNew() {}
}  // namespace
#else
namespace {
void countNew() {
  countAllocation();
}
}  // namespace
#endif

#if !defined(MRQP_SANITIZE)
// Not inlined: GCC would otherwise pair an inlined malloc or free with `new` or `delete`
// and warn of a mismatch.
[[gnu::noinline]] void* operator new(std::size_t n) {
  countNew();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](std::size_t n) {
  return operator new(n);
}
[[gnu::noinline]] void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  countNew();
  return std::malloc(n ? n : 1);
}
[[gnu::noinline]] void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return operator new(n, std::nothrow);
}
[[gnu::noinline]] void* operator new(std::size_t n, std::align_val_t a) {
  // aligned_alloc is not interposed: counted here.
  countAllocation();
  const auto align = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(align, (n + align - 1) / align * align)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](std::size_t n, std::align_val_t a) {
  return operator new(n, a);
}
[[gnu::noinline]] void operator delete(void* p) noexcept {
  std::free(p);
}
[[gnu::noinline]] void operator delete[](void* p) noexcept {
  std::free(p);
}
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
[[gnu::noinline]] void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
[[gnu::noinline]] void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
[[gnu::noinline]] void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
[[gnu::noinline]] void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
[[gnu::noinline]] void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}

#endif  // !MRQP_SANITIZE

namespace mrqp::testing {

AllocationCounter::AllocationCounter() {
  gAllocations = 0;
  gCounting = true;
}

AllocationCounter::~AllocationCounter() {
  gCounting = false;
}

long AllocationCounter::count() const {
  return gAllocations.load();
}

void AllocationCounter::pause() {
  gCounting = false;
}

void AllocationCounter::resume() {
  gCounting = true;
}

}  // namespace mrqp::testing
