// How the process keeps memory it frees (glibc's malloc).
#pragma once

namespace washboard::core {

// glibc hands blocks above 128 KiB back to the kernel when they are freed, and this program
// frees and allocates many of 1-10 MB over and over (a figure's pixels, its PNG rows and
// strips, a sweep cell's grids): every allocation then faults its pages in again, which on
// a virtual machine costs more than the work (BM_FigurePng/consolidation, a figure drawn,
// read back and encoded: 84.5 ms, 24.5 ms with this). Keeps such blocks in the process:
// blocks of up to 32 MiB come from the heap, and the heap is trimmed only beyond 256 MiB
// free. Call once, first thing in main.
void keep_freed_memory();

}  // namespace washboard::core
