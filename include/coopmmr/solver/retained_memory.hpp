#pragma once
// Process-wide allocator setting for programs that solve many NLPs in a row.

namespace coopmmr::solver {

/// Asks the C library's allocator to keep freed memory in the process for
/// reuse instead of handing it back to the kernel: blocks up to 32 MB come
/// from the heap rather than from a fresh mmap each, and the heap's top is
/// not trimmed. Every solve builds and frees its KKT system, patterns and
/// work vectors (0.1-2 MB each). With glibc's defaults each of those went
/// back to the kernel and the next solve page-faulted it in again: 8.9 k
/// page faults in a 1 s run of compare, and about 7 % of its CPU time in
/// the kernel's fault path on this 2-core VM. The price is that the
/// process keeps its peak heap for its lifetime.
///
/// Call once at the start of main(), before other threads start. Returns
/// false where the allocator is not glibc's (nothing changes) or glibc
/// refused one of the two settings.
bool RetainFreedMemory();

}  // namespace coopmmr::solver
