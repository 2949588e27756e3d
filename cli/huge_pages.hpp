#pragma once

namespace atelier::cli {

// Restarts this process (execv of /proc/self/exe with the same argv) with glibc's
// transparent-huge-page malloc tunable set, when the kernel offers THP on request (madvise mode)
// and the tunable is not set yet. Fresh pages are the main cold-start cost on the VMs this runs
// on (about 10 us per 4 KiB fault: llvmpipe's framebuffers, LLVM's JIT, Assimp's import), and 2
// MiB pages cut the faults about four times; see docs/PERFORMANCE.md. Returns normally (nothing
// changed) when THP is off or always on, the tunable is already present, ATELIER_HUGE_PAGES=0,
// or the exec fails.
void restartWithHugePages(char** argv);

}  // namespace atelier::cli
