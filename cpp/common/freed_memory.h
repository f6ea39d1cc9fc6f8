// Stretches of work during which the process keeps the memory it frees.
#pragma once

namespace tetrapore {

/// Begins (keep = true) or ends (false) a stretch of work during which
/// freed memory stays with the process, to be reused, instead of going back
/// to the system at once. Why: a displacement allocates and frees arrays of
/// tens to hundreds of MB, and glibc maps each one afresh, so every page is
/// faulted in and zeroed by the kernel again (measured: a third of a
/// 1e6-sphere capillary cycle's time went to the kernel). During a stretch, large blocks come from
/// the heap and freed ones are reused; when the outermost stretch ends, the
/// usual policy returns and the free memory goes back to the system
/// (malloc_trim). Stretches nest and may overlap across threads. Without glibc
/// this only counts.
/// @return the number of stretches under way after the call
int keep_freed_memory(bool keep);

}  // namespace tetrapore
