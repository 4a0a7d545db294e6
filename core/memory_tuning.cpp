#include "core/memory_tuning.h"

#include <malloc.h>

namespace washboard::core {

void keep_freed_memory() {
  // Either call also turns off glibc's dynamic threshold, which would otherwise move with
  // the first large free.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

}  // namespace washboard::core
