#pragma once
// Memory of this process, for the long-run test and benchmark: resident set size
// (/proc/self/statm) and heap bytes in use (glibc's mallinfo2 over every arena, or the
// sanitizer allocator's count in ASan/TSan builds, where malloc is theirs).

#include <cstdio>
#include <fstream>

#include <malloc.h>
#include <unistd.h>

#ifdef GAITSTUDIO_SANITIZER_BUILD
#include <sanitizer/allocator_interface.h>
#endif

namespace gs::test {

/// Resident set size now, in bytes.
inline long residentBytes() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return resident * ::sysconf(_SC_PAGESIZE);
}

/// Heap bytes allocated and not yet freed.
inline long heapInUseBytes() {
#ifdef GAITSTUDIO_SANITIZER_BUILD
  return static_cast<long>(__sanitizer_get_current_allocated_bytes());
#else
  const struct mallinfo2 m = ::mallinfo2();
  return static_cast<long>(m.uordblks + m.hblkhd);
#endif
}

}  // namespace gs::test
