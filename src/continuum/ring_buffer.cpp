#include "continuum/ring_buffer.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <cstdlib>
#include <new>
#include <utility>

namespace continuum {

MirroredRing::MirroredRing(MirroredRing&& o) noexcept
    : m_data(std::exchange(o.m_data, nullptr)),
      m_capacity(std::exchange(o.m_capacity, 0)),
      m_bytes(std::exchange(o.m_bytes, 0)),
      m_mirrored(std::exchange(o.m_mirrored, false)) {}

MirroredRing& MirroredRing::operator=(MirroredRing&& o) noexcept {
  if (this != &o) {
    release();
    m_data = std::exchange(o.m_data, nullptr);
    m_capacity = std::exchange(o.m_capacity, 0);
    m_bytes = std::exchange(o.m_bytes, 0);
    m_mirrored = std::exchange(o.m_mirrored, false);
  }
  return *this;
}

MirroredRing::~MirroredRing() {
  release();
}

void MirroredRing::release() {
  if (!m_data) return;
  if (m_mirrored)
    munmap(m_data, 2 * m_bytes);
  else
    std::free(m_data);
  m_data = nullptr;
  m_capacity = m_bytes = 0;
  m_mirrored = false;
}

namespace {

bool g_mirroring = true;

// Two adjacent mappings of one anonymous memory file of `bytes` (a multiple of the page size), or
// nullptr.
void* map_twice(std::size_t bytes) {
  const int fd = memfd_create("shaker-ring", MFD_CLOEXEC);
  if (fd < 0) return nullptr;
  void* out = nullptr;
  if (ftruncate(fd, off_t(bytes)) == 0) {
    // Reserve the whole range, then map the file over each half.
    void* base = mmap(nullptr, 2 * bytes, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (base != MAP_FAILED) {
      char* b = static_cast<char*>(base);
      const bool ok = mmap(b, bytes, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_FIXED, fd, 0) == b &&
                      mmap(b + bytes, bytes, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_FIXED, fd, 0) == b + bytes;
      if (ok)
        out = base;
      else
        munmap(base, 2 * bytes);
    }
  }
  close(fd);  // the mappings keep the memory
  return out;
}

}  // namespace

void MirroredRing::set_mirroring_enabled(bool on) {
  g_mirroring = on;
}

void MirroredRing::reserve(std::size_t n) {
  if (n <= m_capacity) return;
  release();
  const std::size_t page = std::size_t(sysconf(_SC_PAGESIZE));
  const std::size_t bytes = ((n * sizeof(double) + page - 1) / page) * page;
  if (void* p = g_mirroring ? map_twice(bytes) : nullptr) {
    m_data = static_cast<double*>(p);
    m_mirrored = true;
  } else {
    m_data = static_cast<double*>(std::aligned_alloc(page, bytes));
    if (!m_data) throw std::bad_alloc();
    m_mirrored = false;
  }
  m_bytes = bytes;
  m_capacity = bytes / sizeof(double);
}

}  // namespace continuum
