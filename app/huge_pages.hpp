// paraquad CLI — transparent huge pages for the heap (glibc's malloc tunable), set by
// starting the process again with it.
#pragma once

namespace paraquad::cli {

/// Where the kernel gives transparent huge pages only on request ("madvise", Debian's
/// default) and glibc's malloc has not been told about them, starts this program again
/// (same pid, arguments and environment) with GLIBC_TUNABLES=glibc.malloc.hugetlb=1, so that
/// malloc asks for them. The mesher's steps free and trim large arrays between them to keep
/// its peak down, and every later step faults its pages in again: 117 000 page faults for
/// the Gulf of Mexico at 2 km, a tenth of its time, against 26 000 with huge pages.
/// Returns (does nothing) when PARAQUAD_HUGE_PAGES=0, when GLIBC_TUNABLES already sets
/// glibc.malloc.hugetlb, under Valgrind, without glibc, or when the exec fails.
/// Call first in main, before MPI or threads start. `argv` as main received it.
void restart_with_huge_pages(char** argv);

/// Whether this process's malloc was told to use transparent huge pages
/// (GLIBC_TUNABLES sets glibc.malloc.hugetlb to 1 or 2): the report's params.huge_pages.
bool huge_pages_requested();

}  // namespace paraquad::cli
