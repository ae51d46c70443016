/// Process-wide heap settings for the estimators' per-frame matrices.
#pragma once

namespace viomc::core {

/// Keeps freed heap memory in the process instead of handing it back to the kernel.
///
/// The EKF reallocates its covariance (n x n doubles, 0.6 MB at n = 273) whenever features
/// enter or leave, and its update allocates P H^T and S every frame. With glibc's defaults the
/// top of the heap is trimmed after such frees, so each frame faults in fresh zeroed pages: perf
/// put ~20 % of an EKF trial in the kernel (page faults) and __brk. Raising the trim threshold to
/// 512 MiB and the mmap threshold to 32 MiB (glibc's ceiling) makes the pages stay mapped; memory
/// held stays bounded by the peak working set. Call once at program start (viomc, viomc_bench);
/// a no-op off glibc. Results do not depend on it.
void RetainFreedMemory();

}  // namespace viomc::core
