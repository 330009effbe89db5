#include "alloc_counter.hpp"

#include <cerrno>
#include <cstddef>

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
}

namespace {
long g_allocations = 0;  // a plain counter: hqp-bench runs one thread
}

namespace hqp::bench {
long allocationCount() { return __atomic_load_n(&g_allocations, __ATOMIC_RELAXED); }
}  // namespace hqp::bench

extern "C" {
void* malloc(std::size_t size) {
  __atomic_fetch_add(&g_allocations, 1, __ATOMIC_RELAXED);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  __atomic_fetch_add(&g_allocations, 1, __ATOMIC_RELAXED);
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  __atomic_fetch_add(&g_allocations, 1, __ATOMIC_RELAXED);
  return __libc_realloc(p, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  __atomic_fetch_add(&g_allocations, 1, __ATOMIC_RELAXED);
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  __atomic_fetch_add(&g_allocations, 1, __ATOMIC_RELAXED);
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  __atomic_fetch_add(&g_allocations, 1, __ATOMIC_RELAXED);
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* p = __libc_memalign(alignment, size);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
}
