#include "python/Exports.hpp"

namespace pe::py {
// Filled in as the Geom part of the core gets its Python entry points.
void exportGeom() {}
} // namespace pe::py
