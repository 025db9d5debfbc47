// A vector of trivially copyable values that keeps its first N elements inside the object.
//
// Written by hand for the codec's per-node adjacency lists: a million nodes with two
// std::vectors each meant two million small heap blocks, pointer chases on every star walk,
// and allocation among the decoder's top costs. Most stars fit inline; larger ones spill to
// the heap. (No packaged library we use offers one; Boost's small_vector would be a new
// dependency for forty lines.)
#pragma once

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>
#include <type_traits>
#include <utility>

namespace salient {

template <typename T, uint32_t N>
class SmallVector {
  static_assert(std::is_trivially_copyable_v<T>);

 public:
  SmallVector() = default;
  SmallVector(const SmallVector&) = delete;
  SmallVector& operator=(const SmallVector&) = delete;
  SmallVector(SmallVector&& o) noexcept { take(o); }
  SmallVector& operator=(SmallVector&& o) noexcept {
    if (this != &o) {
      release();
      take(o);
    }
    return *this;
  }
  ~SmallVector() { release(); }

  T* data() { return on_heap() ? heap() : inline_data(); }
  const T* data() const { return on_heap() ? heap() : inline_data(); }
  T* begin() { return data(); }
  T* end() { return data() + size_; }
  const T* begin() const { return data(); }
  const T* end() const { return data() + size_; }
  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  T& operator[](size_t i) { return data()[i]; }
  const T& operator[](size_t i) const { return data()[i]; }
  void clear() { size_ = 0; }
  /// Shrinks to n <= size() entries.
  void resize(size_t n) { size_ = static_cast<uint32_t>(n); }

  void reserve(size_t n) {
    if (n <= capacity_) return;
    T* grown = static_cast<T*>(std::malloc(n * sizeof(T)));
    if (!grown) {
#if defined(__cpp_exceptions)
      throw std::bad_alloc();
#else
      std::abort();  // the decoder's -fno-exceptions builds (web/): out of memory ends the run
#endif
    }
    std::memcpy(grown, data(), size_ * sizeof(T));
    release();
    set_heap(grown);
    capacity_ = static_cast<uint32_t>(n);
  }
  void push_back(const T& v) {
    if (size_ == capacity_) reserve(size_t{capacity_} * 2);
    data()[size_++] = v;
  }

 private:
  // The inline elements and the heap pointer share the storage: a list is in one or the other
  // (capacity above N: on the heap). That makes an 8-entry list of 32-bit ids 40 bytes, not 48.
  static constexpr size_t kStorage = N * sizeof(T) > sizeof(T*) ? N * sizeof(T) : sizeof(T*);

  bool on_heap() const { return capacity_ > N; }
  // No std::launder here: with it GCC 12 dropped whole loops that only prefetch through these
  // pointers (Complex::prefetch_neighbour_cells), which cost 10% of a decode.
  T* inline_data() { return reinterpret_cast<T*>(storage_); }
  const T* inline_data() const { return reinterpret_cast<const T*>(storage_); }
  T* heap() const {
    T* p;
    std::memcpy(&p, storage_, sizeof p);
    return p;
  }
  void set_heap(T* p) { std::memcpy(storage_, &p, sizeof p); }

  void take(SmallVector& o) {
    size_ = o.size_;
    capacity_ = o.capacity_;
    std::memcpy(storage_, o.storage_, on_heap() ? sizeof(T*) : size_ * sizeof(T));
    o.size_ = 0;
    o.capacity_ = N;
  }
  void release() {
    if (on_heap()) std::free(heap());
    capacity_ = N;
  }

  uint32_t size_ = 0;
  uint32_t capacity_ = N;
  alignas(T*) alignas(T) unsigned char storage_[kStorage];
};

}  // namespace salient
