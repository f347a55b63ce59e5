// Counts the heap allocations of the test executable that includes it (include it in exactly one
// translation unit), so a test can assert that a loop allocates nothing. It replaces the global
// operator new/delete, which are counted always (allocation_count() before and after). In a build
// without AddressSanitizer (whose interceptors own malloc) it also interposes malloc, calloc,
// realloc, aligned_alloc, posix_memalign, memalign and free, forwarding them to glibc's
// __libc_malloc family; those are counted only while an AllocationCountingScope is alive, since
// the C library and the dynamic loader allocate before main and the test's own printf does too.
// Inside a scope, C code (LCM, parts of FCL) and C++ alike are seen, each allocation once.
#pragma once

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define PIGEON_TEST_COUNTS_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PIGEON_TEST_COUNTS_MALLOC 0
#endif
#endif
#ifndef PIGEON_TEST_COUNTS_MALLOC
#define PIGEON_TEST_COUNTS_MALLOC 1
#endif

namespace pigeon_test {

// Constant-initialised, so the allocator may touch them before any constructor has run.
inline std::atomic<int> allocation_counting_scopes{0};
inline std::atomic<long long> counted_allocations{0};

// Every operator new so far, and every malloc-family call made while a scope was alive.
inline std::atomic<long long>& allocation_count() noexcept { return counted_allocations; }

// The malloc family is counted from construction to destruction; allocations() is everything
// counted meanwhile (operator new included).
class AllocationCountingScope {
 public:
  AllocationCountingScope() noexcept : start_(allocation_count().load()) { allocation_counting_scopes.fetch_add(1); }
  ~AllocationCountingScope() { allocation_counting_scopes.fetch_sub(1); }
  AllocationCountingScope(const AllocationCountingScope&) = delete;
  AllocationCountingScope& operator=(const AllocationCountingScope&) = delete;
  long long allocations() const noexcept { return allocation_count().load() - start_; }

 private:
  long long start_;
};

inline void note_c_allocation() noexcept {
  if (allocation_counting_scopes.load(std::memory_order_relaxed) > 0)
    counted_allocations.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace pigeon_test

#if PIGEON_TEST_COUNTS_MALLOC
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* memory, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* memory);

void* malloc(std::size_t size) noexcept {
  pigeon_test::note_c_allocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  pigeon_test::note_c_allocation();
  return __libc_calloc(count, size);
}
void* realloc(void* memory, std::size_t size) noexcept {
  pigeon_test::note_c_allocation();
  return __libc_realloc(memory, size);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  pigeon_test::note_c_allocation();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  pigeon_test::note_c_allocation();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return EINVAL;
  pigeon_test::note_c_allocation();
  void* memory = __libc_memalign(alignment, size);
  if (memory == nullptr) return ENOMEM;
  *out = memory;
  return 0;
}
void free(void* memory) noexcept { __libc_free(memory); }
}
#endif

namespace pigeon_test {

// operator new takes its memory from glibc directly, so that a scope does not count it twice.
inline void* allocate_for_new(std::size_t size) {
  ++counted_allocations;
  if (size == 0) size = 1;
#if PIGEON_TEST_COUNTS_MALLOC
  if (void* memory = __libc_malloc(size)) return memory;
#else
  if (void* memory = std::malloc(size)) return memory;
#endif
  throw std::bad_alloc();
}

inline void* allocate_aligned_for_new(std::size_t size, std::align_val_t alignment) {
  ++counted_allocations;
  const std::size_t align = static_cast<std::size_t>(alignment);
#if PIGEON_TEST_COUNTS_MALLOC
  if (void* memory = __libc_memalign(align, size == 0 ? 1 : size)) return memory;
#else
  if (void* memory = std::aligned_alloc(align, (size + align - 1) / align * align)) return memory;
#endif
  throw std::bad_alloc();
}

}  // namespace pigeon_test

void* operator new(std::size_t size) { return pigeon_test::allocate_for_new(size); }
void* operator new[](std::size_t size) { return pigeon_test::allocate_for_new(size); }
void* operator new(std::size_t size, std::align_val_t alignment) {
  return pigeon_test::allocate_aligned_for_new(size, alignment);
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return pigeon_test::allocate_aligned_for_new(size, alignment);
}
void operator delete(void* memory) noexcept { std::free(memory); }
void operator delete[](void* memory) noexcept { std::free(memory); }
void operator delete(void* memory, std::size_t) noexcept { std::free(memory); }
void operator delete[](void* memory, std::size_t) noexcept { std::free(memory); }
void operator delete(void* memory, std::align_val_t) noexcept { std::free(memory); }
void operator delete[](void* memory, std::align_val_t) noexcept { std::free(memory); }
void operator delete(void* memory, std::size_t, std::align_val_t) noexcept { std::free(memory); }
void operator delete[](void* memory, std::size_t, std::align_val_t) noexcept { std::free(memory); }
