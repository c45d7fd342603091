// cargoslip DEM: the engine's largest arrays (the neighbour pairs and their contact histories) on
// transparent huge pages. A 200,000-sphere pile walks some 100 MB of pair data a step; on 4 KiB
// pages that is 25,000 pages against a TLB of a few thousand entries, and a list build that
// allocates its arrays afresh pays a page fault per 4 KiB. An allocation of 2 MiB or more is
// aligned to 2 MiB and marked MADV_HUGEPAGE before it is first touched (Linux; the kernel may
// still use small pages: it changes speed, never a value). Measured on the 200,000-sphere pile,
// 2026-12-22 (results/benchmarks.md): 3 % faster; freeing the previous build's lists after each
// build cost 5 % on huge pages and 16 % on 4 KiB pages (Settings::keep_old_list_bytes).
#pragma once
#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace cs::dem {

template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t kHugePage = std::size_t(2) << 20;

  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHugePage) {
      if (void* p = std::malloc(bytes > 0 ? bytes : 1)) return static_cast<T*>(p);
      throw std::bad_alloc();
    }
    const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void* p = std::aligned_alloc(kHugePage, rounded);
    if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, rounded, MADV_HUGEPAGE);  // advice only: a refusal leaves small pages
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t) { std::free(p); }

  template <class U>
  bool operator==(const HugePageAllocator<U>&) const { return true; }
  template <class U>
  bool operator!=(const HugePageAllocator<U>&) const { return false; }
};

/// A std::vector whose storage, once 2 MiB or more, lies on huge pages.
template <class T>
using BigVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace cs::dem
