#include "python/Exports.hpp"

namespace pe::py {
// Filled in as the BoundaryGeom part of the core gets its Python entry points.
void exportBoundaryGeom() {}
} // namespace pe::py
