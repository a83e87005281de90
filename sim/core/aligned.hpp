#pragma once
// An allocator whose blocks start on an A-byte boundary (default: a 64-byte cache line), for
// arrays of fixed-size rows that vector kernels load and store whole: a 64-byte row that starts
// on a line boundary is one cache line, not two (glibc's large blocks start 16 bytes into a
// page, so every such row would straddle two lines).
#include <cstddef>
#include <new>
#include <vector>

namespace granbeam {

template <class T, std::size_t A = 64>
struct AlignedAllocator {
  using value_type = T;
  template <class U>
  struct rebind {
    using other = AlignedAllocator<U, A>;
  };
  AlignedAllocator() = default;
  template <class U>
  AlignedAllocator(const AlignedAllocator<U, A>&) noexcept {}
  T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new (n * sizeof(T), std::align_val_t{A}));
  }
  void deallocate(T* p, std::size_t) noexcept { ::operator delete (p, std::align_val_t{A}); }
  template <class U>
  bool operator==(const AlignedAllocator<U, A>&) const noexcept {
    return true;
  }
};

template <class T, std::size_t A = 64>
using AlignedVector = std::vector<T, AlignedAllocator<T, A>>;

}  // namespace granbeam
