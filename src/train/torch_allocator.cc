#include "train/torch_allocator.h"

#include <c10/core/CPUAllocator.h>

#include <cstdlib>
#include <mutex>
#include <new>
#include <unordered_map>
#include <vector>

namespace gesture::train {
namespace {

// Every block has a 64-byte header (its size class) in front of the data, so the data keeps c10's 64-byte
// alignment and the deleter needs only the data pointer.
constexpr size_t kHeader = 64;
constexpr size_t kMinCached = size_t{64} << 10;  // smaller blocks: glibc's own free lists serve them well

// Size classes: 64-byte multiples below kMinCached, then 8 classes per power of two (at most 12.5% slack).
size_t SizeClass(size_t n) {
  if (n < kMinCached) return (n + 63) / 64 * 64;
  int k = 63 - __builtin_clzll(static_cast<unsigned long long>(n));
  const size_t step = size_t{1} << (k - 3);
  return (n + step - 1) / step * step;
}

struct Cache {
  std::mutex mutex;
  bool active = false;
  size_t max_bytes = 0, cached_bytes = 0, hits = 0, misses = 0;
  int depth = 0;
  std::unordered_map<size_t, std::vector<void*>> free;  // size class -> block bases

  void ReleaseAll() {  // with mutex held
    for (auto& [size, blocks] : free)
      for (void* base : blocks) std::free(base);
    free.clear();
    cached_bytes = 0;
  }
};

Cache& TheCache() {
  static Cache* cache = new Cache;  // never destroyed: tensors may be freed during static destruction
  return *cache;
}

void Delete(void* data) {
  if (data == nullptr) return;
  char* base = static_cast<char*>(data) - kHeader;
  const size_t size = *reinterpret_cast<size_t*>(base);
  if (size >= kMinCached) {
    Cache& c = TheCache();
    std::lock_guard<std::mutex> lock(c.mutex);
    if (c.active && c.cached_bytes + size <= c.max_bytes) {
      c.free[size].push_back(base);
      c.cached_bytes += size;
      return;
    }
  }
  std::free(base);
}

struct CachingAllocator final : c10::Allocator {
  c10::DataPtr allocate(size_t n) const override {
    if (n == 0) return {nullptr, nullptr, &Delete, c10::Device(c10::DeviceType::CPU)};
    const size_t size = SizeClass(n);
    void* base = nullptr;
    if (size >= kMinCached) {
      Cache& c = TheCache();
      std::lock_guard<std::mutex> lock(c.mutex);
      auto it = c.free.find(size);
      if (it != c.free.end() && !it->second.empty()) {
        base = it->second.back();
        it->second.pop_back();
        c.cached_bytes -= size;
        ++c.hits;
      } else {
        ++c.misses;
      }
    }
    if (base == nullptr) {
      base = std::aligned_alloc(c10::gAlignment, kHeader + size);
      if (base == nullptr) throw std::bad_alloc();
    }
    *static_cast<size_t*>(base) = size;
    void* data = static_cast<char*>(base) + kHeader;
    return {data, data, &Delete, c10::Device(c10::DeviceType::CPU)};
  }
  c10::DeleterFnPtr raw_deleter() const override { return &Delete; }
};

CachingAllocator& TheAllocator() {
  static CachingAllocator* allocator = new CachingAllocator;  // never destroyed, like the cache
  return *allocator;
}

// c10 keeps the allocator of the highest priority set so far; the default CPU allocator registers with 0.
constexpr uint8_t kPriority = 255;

}  // namespace

ScopedCachingCpuAllocator::ScopedCachingCpuAllocator(size_t max_cached_bytes) {
  static_assert(kHeader % c10::gAlignment == 0, "the header must keep c10's alignment");
  Cache& c = TheCache();
  std::lock_guard<std::mutex> lock(c.mutex);
  if (c.depth++ > 0) return;
  c.active = true;
  c.max_bytes = max_cached_bytes;
  c.hits = c.misses = 0;
  previous_ = c10::GetCPUAllocator();
  c10::SetCPUAllocator(&TheAllocator(), kPriority);
  installed_ = true;
}

ScopedCachingCpuAllocator::~ScopedCachingCpuAllocator() {
  Cache& c = TheCache();
  std::lock_guard<std::mutex> lock(c.mutex);
  --c.depth;
  if (!installed_) return;
  c10::SetCPUAllocator(previous_, kPriority);
  c.active = false;
  c.ReleaseAll();
}

size_t ScopedCachingCpuAllocator::cache_hits() {
  Cache& c = TheCache();
  std::lock_guard<std::mutex> lock(c.mutex);
  return c.hits;
}

size_t ScopedCachingCpuAllocator::cache_misses() {
  Cache& c = TheCache();
  std::lock_guard<std::mutex> lock(c.mutex);
  return c.misses;
}

}  // namespace gesture::train
