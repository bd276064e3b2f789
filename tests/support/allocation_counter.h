#pragma once
// interposes the glibc allocation functions and counts calls (Eigen allocates through malloc,
// operator new ends in malloc too). Include this header in exactly one source file of a test
// executable; such executables are not built under sanitizers, which interpose them themselves.

#include <atomic>
#include <cerrno>
#include <cstddef>

namespace dcada::test {
inline std::atomic<long> g_allocations{0};
/// allocation calls so far in this process
inline long Allocations() { return g_allocations.load(std::memory_order_relaxed); }
}  // namespace dcada::test

// NOLINTBEGIN(misc-definitions-in-headers, bugprone-reserved-identifier): this header must
// define the global allocation functions to replace glibc's (one including source per test
// executable), and the replacements call glibc's internal entry points __libc_*
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t nmemb, std::size_t size);
void* __libc_realloc(void* ptr, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);

void* malloc(std::size_t size) noexcept {
  dcada::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}

// parameter names as in glibc's declarations
void* calloc(std::size_t nmemb, std::size_t size) noexcept {
  dcada::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(nmemb, size);
}

void* realloc(void* ptr, std::size_t size) noexcept {
  dcada::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(ptr, size);
}

void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  dcada::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}

int posix_memalign(void** memptr, std::size_t alignment, std::size_t size) noexcept {
  dcada::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* ptr = __libc_memalign(alignment, size);
  if (ptr == nullptr) return ENOMEM;
  *memptr = ptr;
  return 0;
}
}
// NOLINTEND(misc-definitions-in-headers, bugprone-reserved-identifier)
