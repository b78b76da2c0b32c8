#pragma once
// Private: an allocator for the large, fully written arrays of a mesh's query structures.
//
// A 1.3 M-triangle scan fills several 40-130 MB arrays; with 4 KiB pages each costs tens of
// thousands of page faults, which on a virtual machine take as long as the filling itself. From
// kLargeBufferBytes up, this allocator aligns the memory to 2 MiB and asks for transparent huge
// pages (madvise; a no-op where they are disabled), and resize() leaves elements
// default-initialised instead of writing zeros the builder overwrites anyway.

#include <sys/mman.h>

#include <cstddef>
#include <cstdlib>
#include <limits>
#include <memory>
#include <new>
#include <vector>

namespace trigrasp::meshes::internal {

inline constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;
inline constexpr std::size_t kLargeBufferBytes = std::size_t{4} << 20;

template <typename T>
struct LargeBufferAllocator {
  using value_type = T;

  LargeBufferAllocator() = default;
  template <typename U>
  LargeBufferAllocator(const LargeBufferAllocator<U>&) noexcept {}  // NOLINT: rebinding

  T* allocate(std::size_t n) {
    if (n > std::numeric_limits<std::size_t>::max() / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kLargeBufferBytes) return std::allocator<T>().allocate(n);
    const std::size_t rounded = (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
    void* p = std::aligned_alloc(kHugePageBytes, rounded);
    if (p == nullptr) throw std::bad_alloc();
    madvise(p, rounded, MADV_HUGEPAGE);  // advisory: failure only means small pages
    return static_cast<T*>(p);
  }

  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kLargeBufferBytes) {
      std::allocator<T>().deallocate(p, n);
    } else {
      std::free(p);
    }
  }

  // Default-initialisation on resize(n): trivial elements stay unwritten until the builder
  // writes them.
  template <typename U>
  void construct(U* p) noexcept(noexcept(::new (static_cast<void*>(p)) U)) {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }

  friend bool operator==(const LargeBufferAllocator&, const LargeBufferAllocator&) { return true; }
  friend bool operator!=(const LargeBufferAllocator&, const LargeBufferAllocator&) { return false; }
};

/// A vector whose storage comes from LargeBufferAllocator.
template <typename T>
using LargeVector = std::vector<T, LargeBufferAllocator<T>>;

}  // namespace trigrasp::meshes::internal
