#include "shape/Tessellation.hpp"

#include <map>
#include <stdexcept>
#include <tuple>

namespace pe {

TriangleMesh tessellate(const PolyEllipsoid& shape, int resolution) {
    if (resolution < 1)
        throw std::invalid_argument("tessellate: resolution = " + std::to_string(resolution) +
                                    " must be >= 1");
    const int N = resolution;
    TriangleMesh mesh;
    std::map<std::tuple<int, int, int>, int> index;
    auto vertex = [&](int i, int j, int k) {
        auto key = std::make_tuple(i, j, k);
        auto it = index.find(key);
        if (it != index.end()) return it->second;
        const Vector3r u = Vector3r(i, j, k).normalized();
        mesh.vertices.push_back(shape.octantAxes(u).cwiseProduct(u));
        const int id = int(mesh.vertices.size()) - 1;
        index.emplace(key, id);
        return id;
    };
    for (int face = 0; face < 8; ++face) {
        const int sx = (face & 1) ? -1 : 1, sy = (face & 2) ? -1 : 1, sz = (face & 4) ? -1 : 1;
        // A reflection through an odd number of planes turns the winding around.
        const bool flip = sx * sy * sz < 0;
        auto v = [&](int i, int j) { return vertex(sx * i, sy * j, sz * (N - i - j)); };
        auto add = [&](int a, int b, int c) { mesh.triangles.emplace_back(a, flip ? c : b, flip ? b : c); };
        for (int i = 0; i < N; ++i)
            for (int j = 0; i + j < N; ++j) {
                add(v(i, j), v(i + 1, j), v(i, j + 1));
                if (i + j + 2 <= N) add(v(i + 1, j), v(i + 1, j + 1), v(i, j + 1));
            }
    }
    return mesh;
}

Real meshArea(const TriangleMesh& mesh) {
    Real A = 0;
    for (const auto& t : mesh.triangles) {
        const Vector3r &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
        A += 0.5 * (b - a).cross(c - a).norm();
    }
    return A;
}

} // namespace pe
