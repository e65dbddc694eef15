#pragma once
// What an engine's containers hold in memory, by structure: capacity times element size of each
// std::vector (not what the allocator adds around them), so that a benchmark can say which structure
// a particle's bytes go to. Read-out only; nothing on a step's path calls it.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace pe {

// (structure, bytes) in the order the rooms list them; several entries may share a name (they add).
using MemoryUse = std::vector<std::pair<std::string, std::size_t>>;

template <class T> std::size_t bytesOf(const std::vector<T>& v) {
    return v.capacity() * sizeof(T);
}

} // namespace pe
