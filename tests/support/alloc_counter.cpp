#include "alloc_counter.hpp"

#include <atomic>
#include <cstddef>

namespace {
std::atomic<std::uint64_t> g_allocations{0};
std::atomic<std::uint64_t> g_deallocations{0};
}  // namespace

extern "C" {
void* __real_malloc(std::size_t size);
void* __real_calloc(std::size_t count, std::size_t size);
void* __real_realloc(void* ptr, std::size_t size);
void __real_free(void* ptr);

void* __wrap_malloc(std::size_t size) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    return __real_malloc(size);
}
void* __wrap_calloc(std::size_t count, std::size_t size) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    return __real_calloc(count, size);
}
void* __wrap_realloc(void* ptr, std::size_t size) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    return __real_realloc(ptr, size);
}
void __wrap_free(void* ptr) {
    if (ptr != nullptr) g_deallocations.fetch_add(1, std::memory_order_relaxed);
    __real_free(ptr);
}
}

namespace fleet::test {
AllocCounts alloc_counts() {
    AllocCounts c;
    c.allocations = g_allocations.load(std::memory_order_relaxed);
    c.deallocations = g_deallocations.load(std::memory_order_relaxed);
    return c;
}
}  // namespace fleet::test
