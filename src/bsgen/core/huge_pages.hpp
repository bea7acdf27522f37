#pragma once
// An allocator for large, short-lived work arrays that asks the kernel for transparent huge pages.

#include <cstddef>
#include <cstdlib>
#include <new>

#include <sys/mman.h>

namespace bsgen {

/// std::allocator's drop-in for big scratch vectors. An allocation of at least 4 MiB is 2 MiB aligned, rounded up to
/// whole 2 MiB pages and advised as transparent huge pages (madvise MADV_HUGEPAGE; the common "madvise" THP mode
/// gives them only on request). First touch then costs one page fault per 2 MiB instead of one per 4 KiB: on the
/// project's VMs the faults of the harmonic extension's fresh work arrays were a third of that stage. If the kernel
/// refuses, the memory is used with normal pages. Smaller allocations go to operator new. Throws std::bad_alloc.
template <class T> struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t kHuge = std::size_t{2} << 20;

  HugePageAllocator() = default;
  template <class U> HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_alloc();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < 2 * kHuge) return static_cast<T*>(::operator new(bytes));
    const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
    void* p = std::aligned_alloc(kHuge, rounded);
    if (!p) throw std::bad_alloc();
    (void)madvise(p, rounded, MADV_HUGEPAGE); // advice only: failure leaves normal pages
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < 2 * kHuge)
      ::operator delete(p);
    else
      std::free(p);
  }
  template <class U> bool operator==(const HugePageAllocator<U>&) const noexcept { return true; }
};

} // namespace bsgen
