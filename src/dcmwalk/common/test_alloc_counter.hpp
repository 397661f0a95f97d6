// Heap-allocation counting for the no-allocation tests (header-only; not part of the library's API).
//
// Replaces the global operator new / delete of the test binary that includes it: include it in exactly ONE
// translation unit of a test executable. Allocations are counted only while g_count_allocs is set:
//   g_allocs = 0; g_count_allocs = true;  block.advance();  g_count_allocs = false;  EXPECT_EQ(g_allocs, 0);
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

namespace dcmwalk::testing {
inline std::atomic<bool> g_count_allocs{false};
inline std::atomic<long> g_allocs{0};
}  // namespace dcmwalk::testing

void* operator new(std::size_t n) {
  if (dcmwalk::testing::g_count_allocs.load(std::memory_order_relaxed))
    dcmwalk::testing::g_allocs.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
