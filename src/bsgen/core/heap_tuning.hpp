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

} // namespace bsgen
