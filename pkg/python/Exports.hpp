#pragma once
// One function per part of the core, each registering its Python classes and functions.
namespace pe::py {
void exportShape();
} // namespace pe::py
