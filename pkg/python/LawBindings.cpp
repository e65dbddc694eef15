#include "python/Exports.hpp"

namespace pe::py {
// Filled in as the Law part of the core gets its Python entry points.
void exportLaw() {}
} // namespace pe::py
