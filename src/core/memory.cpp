#include "core/memory.hpp"

#include <cstdio>
#include <cstring>

namespace core {

MemoryUsage memory_usage() {
  MemoryUsage m;
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return m;
  char line[256];
  while (std::fgets(line, sizeof line, f)) {
    double kb = 0;
    auto field = [&](const char* name, double& out) {
      const std::size_t n = std::strlen(name);
      if (std::strncmp(line, name, n) == 0 && std::sscanf(line + n, "%lf", &kb) == 1) out = kb * 1024.0;
    };
    field("VmHWM:", m.peak_resident);
    field("VmRSS:", m.resident);
    field("RssAnon:", m.private_resident);
    field("RssFile:", m.file_resident);
    field("RssShmem:", m.shared_memory);
  }
  std::fclose(f);
  return m;
}

}  // namespace core
