// Freed memory kept during stretches of work: see freed_memory.h.
#include "common/freed_memory.h"

#include <mutex>
#include <stdexcept>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace tetrapore {
namespace {

std::mutex stretch_mutex;
int stretches = 0;

void apply(bool keep) {
#if defined(__GLIBC__)
  // Kept: blocks up to 1 GiB from the heap, which is not trimmed. Usual:
  // the ceiling glibc's own sliding threshold reaches (32 MiB on 64-bit),
  // trimming above twice that, as it would set them itself.
  constexpr int kKept = 1 << 30, kUsualMap = 32 << 20;
  mallopt(M_MMAP_THRESHOLD, keep ? kKept : kUsualMap);
  mallopt(M_TRIM_THRESHOLD, keep ? kKept : 2 * kUsualMap);
  if (!keep) malloc_trim(0);
#else
  (void)keep;
#endif
}

}  // namespace

int keep_freed_memory(bool keep) {
  std::lock_guard<std::mutex> lock(stretch_mutex);
  if (!keep && stretches == 0)
    throw std::logic_error("keep_freed_memory(false) without a stretch under way");
  const int before = stretches;
  stretches += keep ? 1 : -1;
  if ((before == 0) != (stretches == 0)) apply(keep);
  return stretches;
}

}  // namespace tetrapore
