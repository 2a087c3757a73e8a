#pragma once
// Memory of this process as the kernel accounts it (Linux /proc/self/status), for run summaries and
// benchmarks. peak_resident: the high-water mark of the resident set (VmHWM), everything included;
// private_resident: the anonymous resident pages now (RssAnon: heap, stacks, private mappings), i.e.
// without the shared libraries' file pages (RssFile), which all ranks of a node share.
namespace core {

struct MemoryUsage {
  double peak_resident = 0;     // bytes (VmHWM)
  double resident = 0;          // bytes (VmRSS)
  double private_resident = 0;  // bytes (RssAnon)
  double file_resident = 0;     // bytes (RssFile)
  double shared_memory = 0;     // bytes (RssShmem: e.g. MPI shared-memory segments)
};

// Zeros where the kernel does not report a field (other systems).
MemoryUsage memory_usage();

}  // namespace core
