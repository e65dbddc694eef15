#include "shape/OctahedronMesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

namespace pe {

const OctahedronMesh& OctahedronMesh::ofLevel(int level) {
    if (level < 0 || level > maxLevel)
        throw std::invalid_argument("OctahedronMesh: level = " + std::to_string(level) + " must be in 0.." +
                                    std::to_string(maxLevel));
    // All levels at once: level 4 is about 1000 vertices, built in well under a millisecond, and a
    // single static keeps the lazy initialisation trivially thread-safe.
    static const std::vector<OctahedronMesh> meshes = [] {
        std::vector<OctahedronMesh> m{octahedron()};
        for (int l = 1; l <= maxLevel; ++l)
            m.push_back(m.back().subdivided());
        return m;
    }();
    return meshes[level];
}

int OctahedronMesh::nearestAxisVertex(const Vector3r& n) {
    int k;
    n.cwiseAbs().maxCoeff(&k);
    return 2 * k + (n[k] > 0 ? 0 : 1);
}

OctahedronMesh OctahedronMesh::octahedron() {
    OctahedronMesh m;
    for (int k = 0; k < 3; ++k) {
        m.directions_.push_back(Vector3r::Unit(k));
        m.directions_.push_back(-Vector3r::Unit(k));
    }
    for (int o = 0; o < 8; ++o) {
        const int x = (o & 1), y = 2 + ((o >> 1) & 1), z = 4 + ((o >> 2) & 1);
        // Reflecting through an odd number of planes reverses the winding.
        const bool flip = __builtin_parity(o);
        m.faces_.emplace_back(x, flip ? z : y, flip ? y : z);
    }
    m.buildAdjacency();
    return m;
}

OctahedronMesh OctahedronMesh::subdivided() const {
    OctahedronMesh m;
    m.level_ = level_ + 1;
    m.directions_ = directions_;
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
        const auto key = std::minmax(a, b);
        const auto it = midpoint.find(key);
        if (it != midpoint.end()) return it->second;
        m.directions_.push_back((directions_[a] + directions_[b]).normalized());
        const int id = int(m.directions_.size()) - 1;
        midpoint.emplace(key, id);
        return id;
    };
    for (const auto& f : faces_) {
        const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
        m.faces_.emplace_back(f[0], ab, ca);
        m.faces_.emplace_back(ab, f[1], bc);
        m.faces_.emplace_back(ca, bc, f[2]);
        m.faces_.emplace_back(ab, bc, ca);
    }
    m.buildAdjacency();
    return m;
}

void OctahedronMesh::buildAdjacency() {
    std::vector<std::vector<int>> adj(directions_.size());
    for (const auto& f : faces_)
        for (int e = 0; e < 3; ++e) {
            // A closed oriented mesh runs each edge a -> b in one face and b -> a in the other, so
            // every end records the other exactly once.
            adj[f[e]].push_back(f[(e + 1) % 3]);
        }
    offsets_.assign(1, 0);
    adjacency_.clear();
    for (auto& a : adj) {
        std::sort(a.begin(), a.end());
        adjacency_.insert(adjacency_.end(), a.begin(), a.end());
        offsets_.push_back(int(adjacency_.size()));
    }
}

} // namespace pe
