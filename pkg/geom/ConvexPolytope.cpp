#include "geom/ConvexPolytope.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>

namespace pe {

ConvexPolytope::ConvexPolytope(std::vector<Vector3r> vertices, const std::vector<std::vector<int>>& faces)
    : vertices_(std::move(vertices)) {
    const int n = int(vertices_.size());
    if (n < 4)
        throw std::invalid_argument("ConvexPolytope: " + std::to_string(n) + " vertices (need at least 4)");
    // Each directed edge must appear once and its reverse once: a closed, consistently wound surface.
    std::map<std::pair<int, int>, int> directed;
    for (std::size_t f = 0; f < faces.size(); ++f) {
        const auto& face = faces[f];
        if (face.size() < 3)
            throw std::invalid_argument("ConvexPolytope: face " + std::to_string(f) + " has " +
                                        std::to_string(face.size()) + " vertices (need at least 3)");
        for (std::size_t k = 0; k < face.size(); ++k) {
            const int a = face[k], b = face[(k + 1) % face.size()];
            if (a < 0 || a >= n)
                throw std::invalid_argument("ConvexPolytope: face " + std::to_string(f) + " names vertex " +
                                            std::to_string(a) + " of " + std::to_string(n));
            if (++directed[{a, b}] > 1)
                throw std::invalid_argument("ConvexPolytope: edge " + std::to_string(a) + "-" +
                                            std::to_string(b) + " appears twice with the same direction");
        }
    }
    for (const auto& [e, count] : directed) {
        if (!directed.count({e.second, e.first}))
            throw std::invalid_argument("ConvexPolytope: edge " + std::to_string(e.first) + "-" +
                                        std::to_string(e.second) +
                                        " belongs to one face only (open surface)");
        if (e.first < e.second) edges_.push_back(e);
    }
    std::vector<std::vector<int>> adjacent(n);
    for (const auto& [a, b] : edges_) {
        adjacent[a].push_back(b);
        adjacent[b].push_back(a);
    }
    firstNeighbour_.assign(1, 0);
    for (int i = 0; i < n; ++i) {
        if (adjacent[i].empty())
            throw std::invalid_argument("ConvexPolytope: vertex " + std::to_string(i) + " is on no face");
        neighbours_.insert(neighbours_.end(), adjacent[i].begin(), adjacent[i].end());
        firstNeighbour_.push_back(int(neighbours_.size()));
    }
    radius_ = 0;
    for (const auto& v : vertices_)
        radius_ = std::max(radius_, v.norm());
}

int ConvexPolytope::support(const Vector3r& d, int warm) const {
    const int n = numVertices();
    // Below this count a scan is as fast as the climb and needs no branch per neighbour list.
    constexpr int scanBelow = 32;
    if (n < scanBelow || warm < 0 || warm >= n) {
        if (n >= scanBelow) {
            warm = 0;
        } else {
            int best = 0;
            Real h = d.dot(vertices_[0]);
            for (int i = 1; i < n; ++i) {
                const Real hi = d.dot(vertices_[i]);
                if (hi > h) {
                    h = hi;
                    best = i;
                }
            }
            return best;
        }
    }
    int at = warm;
    Real h = d.dot(vertices_[at]);
    // Strict increase at every move: the climb ends, and ties keep the vertex already reached.
    for (;;) {
        int next = at;
        for (const int* j = neighboursBegin(at); j != neighboursEnd(at); ++j) {
            const Real hj = d.dot(vertices_[*j]);
            if (hj > h) {
                h = hj;
                next = *j;
            }
        }
        if (next == at) break;
        at = next;
    }
    return at;
}

} // namespace pe
