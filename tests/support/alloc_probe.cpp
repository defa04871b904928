// See alloc_probe.hpp. Test-only: never linked into flight code.
#include "alloc_probe.hpp"

#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define UAV_PROBE_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define UAV_PROBE_ASAN 1
#endif
#endif

namespace {
struct State {
  bool armed = false;
  alloc_probe::Counts c{};
};
// initial-exec: no allocation on first TLS access from inside malloc.
__attribute__((tls_model("initial-exec"))) thread_local State g_state;

// An allocation of n bytes (counted in `calls`: mallocs or news) and a release
// of p (frees or deletes; a null pointer is no release), while armed.
inline void count_allocation(std::uint64_t alloc_probe::Counts::*calls, std::size_t n) noexcept {
  if (g_state.armed) {
    ++(g_state.c.*calls);
    g_state.c.bytes += n;
  }
}
inline void count_release(std::uint64_t alloc_probe::Counts::*calls, const void* p) noexcept {
  if (g_state.armed && p != nullptr) {
    ++(g_state.c.*calls);
  }
}
inline void count_malloc(std::size_t n) noexcept { count_allocation(&alloc_probe::Counts::mallocs, n); }
inline void count_free(const void* p) noexcept { count_release(&alloc_probe::Counts::frees, p); }
inline void count_new(std::size_t n) noexcept { count_allocation(&alloc_probe::Counts::news, n); }
inline void count_delete(const void* p) noexcept { count_release(&alloc_probe::Counts::deletes, p); }
}  // namespace

namespace alloc_probe {
void arm() noexcept { g_state.armed = true; }
void disarm() noexcept { g_state.armed = false; }
void reset() noexcept { g_state.c = Counts{}; }
Counts counts() noexcept { return g_state.c; }
}  // namespace alloc_probe

#if defined(UAV_PROBE_ASAN)
// Declared here because GCC does not ship <sanitizer/allocator_interface.h>.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void on_malloc(const volatile void*, std::size_t n) { count_malloc(n); }
void on_free(const volatile void* p) { count_free(const_cast<const void*>(p)); }
struct HookInstaller {
  HookInstaller() { __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free); }
} g_installer;
}  // namespace
namespace alloc_probe {
bool observes_malloc() noexcept { return true; }
}  // namespace alloc_probe
#define UAV_RAW_MALLOC std::malloc
#define UAV_RAW_FREE std::free
#define UAV_RAW_MEMALIGN(a, n) std::aligned_alloc(a, ((n) + (a)-1) / (a) * (a))
#else
extern "C" {
void* __libc_malloc(std::size_t);
void __libc_free(void*);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void* __libc_valloc(std::size_t);
void* __libc_pvalloc(std::size_t);

void* malloc(std::size_t n) {
  count_malloc(n);
  return __libc_malloc(n);
}
void free(void* p) {
  count_free(p);
  __libc_free(p);
}
void* calloc(std::size_t a, std::size_t b) {
  count_malloc(a * b);
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) {
  count_malloc(n);
  return __libc_realloc(p, n);
}
void* memalign(std::size_t a, std::size_t n) {
  count_malloc(n);
  return __libc_memalign(a, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
  count_malloc(n);
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) {
  count_malloc(n);
  void* p = __libc_memalign(a, n);
  if (p == nullptr) {
    return 12;  // ENOMEM
  }
  *out = p;
  return 0;
}
void* valloc(std::size_t n) {
  count_malloc(n);
  return __libc_valloc(n);
}
void* pvalloc(std::size_t n) {
  count_malloc(n);
  return __libc_pvalloc(n);
}
}  // extern "C"
namespace alloc_probe {
bool observes_malloc() noexcept { return true; }
}  // namespace alloc_probe
#define UAV_RAW_MALLOC __libc_malloc
#define UAV_RAW_FREE __libc_free
#define UAV_RAW_MEMALIGN(a, n) __libc_memalign(a, n)
#endif

// operator new/delete: counted separately from malloc and forwarded to the
// raw allocator so one call is not counted twice in plain builds.
namespace {
void* do_new(std::size_t n) {
  count_new(n);
  void* p = UAV_RAW_MALLOC(n == 0 ? 1 : n);
  if (p == nullptr) {
    std::abort();
  }
  return p;
}
void* do_new_aligned(std::size_t n, std::align_val_t a) {
  count_new(n);
  void* p = UAV_RAW_MEMALIGN(static_cast<std::size_t>(a), n == 0 ? 1 : n);
  if (p == nullptr) {
    std::abort();
  }
  return p;
}
void do_delete(void* p) noexcept {
  count_delete(p);
  UAV_RAW_FREE(p);
}
}  // namespace

void* operator new(std::size_t n) { return do_new(n); }
void* operator new[](std::size_t n) { return do_new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return do_new(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return do_new(n); }
void* operator new(std::size_t n, std::align_val_t a) { return do_new_aligned(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return do_new_aligned(n, a); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return do_new_aligned(n, a);
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return do_new_aligned(n, a);
}
void operator delete(void* p) noexcept { do_delete(p); }
void operator delete[](void* p) noexcept { do_delete(p); }
void operator delete(void* p, std::size_t) noexcept { do_delete(p); }
void operator delete[](void* p, std::size_t) noexcept { do_delete(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { do_delete(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { do_delete(p); }
void operator delete(void* p, std::align_val_t) noexcept { do_delete(p); }
void operator delete[](void* p, std::align_val_t) noexcept { do_delete(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { do_delete(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { do_delete(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { do_delete(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { do_delete(p); }
