#pragma once
// Process-level tuning of glibc's heap for runs that allocate and free hundreds of MB of arrays stage after stage.

#include <optional>
#include <string>

namespace bsgen {

/// The GLIBC_TUNABLES value that adds glibc.malloc.hugetlb=1 to `current` (the variable's value, or null when unset),
/// keeping the tunables already there; nothing when `current` names glibc.malloc.hugetlb already (the user's choice
/// or an earlier re-execution stands).
std::optional<std::string> huge_page_tunables(const char* current);

/// Re-executes the running program (/proc/self/exe, same arguments, the environment with huge_page_tunables set), so
/// that glibc (≥ 2.35) advises its heap as transparent huge pages (the common THP mode "madvise" gives them only on
/// request). glibc reads tunables only at start-up, hence the re-execution, a small fixed cost. Why: on virtual
/// machines every first touch of a 4 KiB page is a page fault of several µs, and a large run touches tens of
/// thousands of pages; with 2 MiB pages an order of magnitude fewer faults remain. Returns without re-executing when
/// huge_page_tunables gives nothing, when BSGEN_NO_REEXEC is set, in a build with AddressSanitizer (its own
/// allocator), off glibc, or when the exec fails (the environment is then restored). Results never depend on it.
void reexec_with_huge_page_heap(char** argv);

/// glibc hands blocks above a dynamic threshold (128 KiB at first) to mmap and returns freed heap tops to the kernel,
/// so each stage's fresh arrays (meshes, grids, per-node fields of megabytes) page-faulted in again. After this call,
/// blocks below 32 MiB (glibc's largest threshold) come from the heap, freed memory stays for the next stage (fewer
/// faults for a little more peak memory), and the heap grows by at least 64 MiB at a time. Process-wide: what the CLI
/// sets at its start. Does nothing off glibc.
void keep_freed_memory();

/// keep_freed_memory for the lifetime of the object, for runs inside a long-lived process (the Python module):
/// afterwards glibc's default settings are restored (dynamic mmap threshold excepted: it stays at its start value,
/// 128 KiB) and the freed memory is handed back to the system (malloc_trim). Nested objects leave the settings to
/// the outermost one.
class FreedMemoryKept {
public:
  FreedMemoryKept();
  ~FreedMemoryKept();
  FreedMemoryKept(const FreedMemoryKept&) = delete;
  FreedMemoryKept& operator=(const FreedMemoryKept&) = delete;
};

} // namespace bsgen
