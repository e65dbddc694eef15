#include "engine/SheetMeshes.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pe {

std::vector<int> SheetMesh::ring(int j) const {
    if (j < 0 || j >= nRings)
        throw std::invalid_argument("SheetMesh: ring " + std::to_string(j) + " out of range [0, " +
                                    std::to_string(nRings) + ")");
    std::vector<int> out(nCirc);
    for (int i = 0; i < nCirc; ++i)
        out[i] = j * nCirc + i;
    return out;
}

SheetMesh cylinderSheet(Real nodeRadius, Real height, int nCirc, const Vector3r& base) {
    if (!(std::isfinite(nodeRadius) && nodeRadius > 0))
        throw std::invalid_argument("cylinderSheet: nodeRadius = " + std::to_string(nodeRadius) +
                                    " must be > 0");
    if (!(std::isfinite(height) && height > 0))
        throw std::invalid_argument("cylinderSheet: height = " + std::to_string(height) + " must be > 0");
    if (nCirc < 6)
        throw std::invalid_argument("cylinderSheet: nCirc = " + std::to_string(nCirc) + " must be >= 6");
    if (!base.allFinite()) throw std::invalid_argument("cylinderSheet: base must be finite");
    const Real side = 2 * nodeRadius * std::sin(M_PI / nCirc);
    const int nRows = std::max(1, int(std::lround(height / (side * std::sqrt(3.0) / 2))));
    const Real dz = height / nRows;
    SheetMesh m;
    m.nCirc = nCirc;
    m.nRings = nRows + 1;
    m.nodes.reserve(std::size_t(m.nRings) * nCirc);
    for (int j = 0; j <= nRows; ++j)
        for (int i = 0; i < nCirc; ++i) {
            const Real a = 2 * M_PI * (i + 0.5 * j) / nCirc;
            m.nodes.push_back(base + Vector3r(nodeRadius * std::cos(a), nodeRadius * std::sin(a), j * dz));
        }
    m.triangles.reserve(2 * std::size_t(nRows) * nCirc);
    for (int j = 0; j < nRows; ++j) {
        const int lo = j * nCirc, hi = (j + 1) * nCirc;
        for (int i = 0; i < nCirc; ++i) {
            const int i1 = (i + 1) % nCirc;
            m.triangles.push_back({lo + i, lo + i1, hi + i});
            m.triangles.push_back({lo + i1, hi + i1, hi + i});
        }
    }
    return m;
}

} // namespace pe
