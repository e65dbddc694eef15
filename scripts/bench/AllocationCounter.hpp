#pragma once
// Counts every heap allocation of the benchmark executable that includes this header (in exactly
// one of its files): the global operator new is replaced, so a timed loop can check that it
// allocates nothing once warm.
#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> allocations{0};
}

void* operator new(std::size_t n) {
    ++allocations;
    if (void* p = std::malloc(n ? n : 1)) return p;
    throw std::bad_alloc();
}
// GCC sees free() in the replaced operator delete applied to what the inlined operator new returned
// and warns of a mismatch; both sides are this file's malloc and free, so the warning is a false one.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept {
    std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
    std::free(p);
}
#pragma GCC diagnostic pop
