#include "bsgen/core/heap_tuning.hpp"

#include <atomic>
#include <cstdlib>

#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <unistd.h>

namespace bsgen {

std::optional<std::string> huge_page_tunables(const char* current) {
  const std::string now = current ? current : "";
  if (now.find("glibc.malloc.hugetlb") != std::string::npos) return std::nullopt;
  return now.empty() ? "glibc.malloc.hugetlb=1" : now + ":glibc.malloc.hugetlb=1";
}

void reexec_with_huge_page_heap(char** argv) {
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
  if (std::getenv("BSGEN_NO_REEXEC")) return;
  const char* current = std::getenv("GLIBC_TUNABLES");
  const std::optional<std::string> tunables = huge_page_tunables(current);
  if (!tunables) return;
  const std::optional<std::string> saved = current ? std::optional<std::string>(current) : std::nullopt;
  if (setenv("GLIBC_TUNABLES", tunables->c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  if (saved)
    setenv("GLIBC_TUNABLES", saved->c_str(), 1);
  else
    unsetenv("GLIBC_TUNABLES");
#else
  (void)argv;
#endif
}

void keep_freed_memory() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 64 << 20);
#endif
}

namespace {
std::atomic<int> kept_depth{0}; // FreedMemoryKept objects alive (runs in several Python threads at once)
} // namespace

FreedMemoryKept::FreedMemoryKept() {
  if (kept_depth.fetch_add(1) == 0) keep_freed_memory();
}

FreedMemoryKept::~FreedMemoryKept() {
  if (kept_depth.fetch_sub(1) != 1) return;
#ifdef __GLIBC__
  // glibc's defaults (mallopt(3)): 128 KiB each.
  mallopt(M_MMAP_THRESHOLD, 128 << 10);
  mallopt(M_TRIM_THRESHOLD, 128 << 10);
  mallopt(M_TOP_PAD, 128 << 10);
  malloc_trim(0);
#endif
}

} // namespace bsgen
