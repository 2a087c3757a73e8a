#pragma once
// A ring buffer of doubles whose storage is mapped twice, back to back: element i + capacity() is the
// same memory as element i, so any range of at most capacity() elements starting below capacity() is
// contiguous in the address space. The RHS kernel's work window of z planes slides through it without
// being copied (docs/continuum.md, "RHS kernel").
//
// Linux only (memfd_create and mmap); where the double mapping cannot be made, mirrored() is false and
// data() is a plain buffer of capacity() elements (the caller then moves its data itself).
#include <cstddef>

namespace continuum {

class MirroredRing {
 public:
  MirroredRing() = default;
  MirroredRing(const MirroredRing&) = delete;
  MirroredRing& operator=(const MirroredRing&) = delete;
  MirroredRing(MirroredRing&& o) noexcept;
  MirroredRing& operator=(MirroredRing&& o) noexcept;
  ~MirroredRing();

  // Capacity of at least n elements (rounded up to whole pages); the contents are lost when it grows.
  void reserve(std::size_t n);
  double* data() { return m_data; }
  const double* data() const { return m_data; }
  std::size_t capacity() const { return m_capacity; }
  bool mirrored() const { return m_mirrored; }

  // Whether reserve() tries the double mapping (default true; false makes every later reserve() take
  // the plain buffer, so that tests can exercise the fallback). Not thread safe.
  static void set_mirroring_enabled(bool on);

 private:
  void release();
  double* m_data = nullptr;
  std::size_t m_capacity = 0;  // elements
  std::size_t m_bytes = 0;     // bytes of one copy of the storage
  bool m_mirrored = false;
};

}  // namespace continuum
