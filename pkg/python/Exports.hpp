#pragma once
// One function per part of the core, each registering its Python classes and functions.
namespace pe::py {
void exportShape();        // ShapeBindings.cpp
void exportAngularShape(); // AngularShapeBindings.cpp
void exportGeom();         // GeomBindings.cpp: PE-PE contact
void exportBoundaryGeom(); // BoundaryGeomBindings.cpp: PE against wall, box, sphere, facet
void exportLaw();          // LawBindings.cpp: Ip2 / Law2
void exportSheet();        // SheetBindings.cpp: the engine's elastic membrane
void exportEngine();       // EngineBindings.cpp: the engine core
void exportDriver();       // DriverBindings.cpp: the stepping loop of polyellipsoid.run
} // namespace pe::py
