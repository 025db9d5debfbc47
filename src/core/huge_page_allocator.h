// An allocator for the codec's big arrays that asks Linux for transparent huge pages.
//
// Decoding a million vertices touches some 200 MB of fresh node, cell and triangle arrays;
// with 4 KiB pages the page faults alone were a tenth of the decoder's time. Blocks of 2 MiB
// and more are aligned to 2 MiB and marked MADV_HUGEPAGE (the default THP mode on Debian 12
// is "madvise"); elsewhere, or for small blocks, this is plain operator new.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace salient {

template <typename T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr size_t kHuge = size_t{2} << 20;

  HugePageAllocator() = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}  // NOLINT(google-explicit-constructor)

  T* allocate(size_t n) {
    const size_t bytes = n * sizeof(T);
#if defined(__linux__)
    if (bytes >= kHuge) {
      void* p = nullptr;
      if (posix_memalign(&p, kHuge, bytes) != 0) throw std::bad_alloc();
      madvise(p, bytes, MADV_HUGEPAGE);  // a hint: failure only costs speed
      return static_cast<T*>(p);
    }
#endif
    return static_cast<T*>(::operator new(bytes));
  }
  void deallocate(T* p, [[maybe_unused]] size_t n) noexcept {
#if defined(__linux__)
    if (n * sizeof(T) >= kHuge) {
      std::free(p);
      return;
    }
#endif
    ::operator delete(p);
  }
  template <typename U>
  bool operator==(const HugePageAllocator<U>&) const noexcept {
    return true;
  }
};

template <typename T>
using BigVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace salient
