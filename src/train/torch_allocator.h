// A caching CPU allocator for libtorch, installed for the duration of a training run (internal to gesture_train).
//
// Why: a training step of the paper configuration allocates and frees ~0.3 GB of activations and gradients
// ([W x 128 x 1024] floats per FFN hidden layer, ~30 MB at 60 words a batch). glibc's malloc serves blocks over
// its mmap threshold (at most 32 MB) with fresh mmap()s and returns trimmed heap tops to the kernel, so every
// step page-faults its working set back in, zero-filled by the kernel: measured 77,000 page faults per step and
// about half the step's CPU time (docs/training.md#throughput). This allocator keeps freed blocks of 64 KiB and
// more in size-class free lists and hands them out again, so after the first step the working set stays mapped.
// Values are unaffected (torch never relies on fresh memory being zero; at::zeros writes its zeros itself).
//
// Usage:
//   {
//     ScopedCachingCpuAllocator caching;   // c10::GetCPUAllocator() is the caching one until the scope ends
//     ... train ...
//   }                                       // previous allocator back, cached blocks released
//
// Blocks allocated inside the scope and freed after it go straight back to the system. Scopes may nest (only the
// outermost installs and restores). Thread-safe: tensors may be freed on any thread.
#pragma once

#include <cstddef>

namespace c10 {
struct Allocator;
}

namespace gesture::train {

class ScopedCachingCpuAllocator {
 public:
  // `max_cached_bytes`: free blocks beyond this total are released instead of cached.
  explicit ScopedCachingCpuAllocator(size_t max_cached_bytes = size_t{4} << 30);
  ~ScopedCachingCpuAllocator();
  ScopedCachingCpuAllocator(const ScopedCachingCpuAllocator&) = delete;
  ScopedCachingCpuAllocator& operator=(const ScopedCachingCpuAllocator&) = delete;

  // Counters of the current (outermost) scope, for tests: blocks served from the cache, and from the system.
  static size_t cache_hits();
  static size_t cache_misses();

 private:
  c10::Allocator* previous_ = nullptr;
  bool installed_ = false;
};

}  // namespace gesture::train
