#include "geom/FacetContacts.hpp"

namespace pe {

namespace {

bool same(const Vector3r& a, const Vector3r& b, Real tol) {
    return (a - b).squaredNorm() <= tol * tol;
}

bool hasVertex(const Facet& f, const Vector3r& p, Real tol) {
    return same(f.v[0], p, tol) || same(f.v[1], p, tol) || same(f.v[2], p, tol);
}

bool hasEdge(const Facet& f, const Vector3r& a, const Vector3r& b, Real tol) {
    for (int k = 0; k < 3; ++k) {
        const Vector3r &p = f.v[k], &q = f.v[(k + 1) % 3];
        if ((same(p, a, tol) && same(q, b, tol)) || (same(p, b, tol) && same(q, a, tol))) return true;
    }
    return false;
}

Vector3r facetNormal(const Facet& f) {
    return (f.v[1] - f.v[0]).cross(f.v[2] - f.v[0]).normalized();
}

// Is unit n (orthogonal to the edge) on the arc between the two facets' normals, each turned to
// n's side? For coplanar facets the arc is the one normal.
bool inEdgeArc(const Vector3r& n, Vector3r a, Vector3r b) {
    if (a.dot(n) < 0) a = -a;
    if (b.dot(n) < 0) b = -b;
    const Vector3r ab = a.cross(b);
    if (ab.norm() <= 1e-9) return (n - a).norm() <= 1e-9;
    return a.cross(n).dot(ab) >= 0 && n.cross(b).dot(ab) >= 0;
}

} // namespace

void selectFacetContacts(const FacetContactRef* c, int count, bool* keep, Real tol) {
    for (int i = 0; i < count; ++i)
        keep[i] = true;
    for (int i = 0; i < count; ++i) {
        const Facet& fi = *c[i].facet;
        const int k = c[i].feature.index;
        switch (c[i].feature.type) {
        case FacetFeature::Edge: {
            const Vector3r &a = fi.v[k], &b = fi.v[(k + 1) % 3];
            for (int j = 0; j < count && keep[i]; ++j) {
                if (j == i) continue;
                const Facet& fj = *c[j].facet;
                if (c[j].feature.type == FacetFeature::Face && hasEdge(fj, a, b, tol)) keep[i] = false;
                // Rule 5: outside the mesh's normal cone at a shared edge.
                if (hasEdge(fj, a, b, tol) && !inEdgeArc(c[i].normal, facetNormal(fi), facetNormal(fj)))
                    keep[i] = false;
                if (c[j].feature.type == FacetFeature::Edge &&
                    (c[j].depth > c[i].depth || (c[j].depth == c[i].depth && j < i))) {
                    const int kj = c[j].feature.index;
                    const Vector3r &aj = fj.v[kj], &bj = fj.v[(kj + 1) % 3];
                    if ((same(a, aj, tol) && same(b, bj, tol)) || (same(a, bj, tol) && same(b, aj, tol)))
                        keep[i] = false;
                }
            }
            break;
        }
        case FacetFeature::Vertex: {
            const Vector3r& p = fi.v[k];
            {
                // Rule 5: where all listed facets around the vertex are coplanar the mesh's normal
                // cone there is their normal alone.
                const Vector3r N = facetNormal(fi);
                bool flat = true, shared = false;
                for (int j = 0; j < count; ++j)
                    if (j != i && hasVertex(*c[j].facet, p, tol)) {
                        shared = true;
                        flat = flat && facetNormal(*c[j].facet).cross(N).norm() <= 1e-9;
                    }
                if (shared && flat && c[i].normal.cross(N).norm() > 1e-9) keep[i] = false;
            }
            for (int j = 0; j < count && keep[i]; ++j) {
                if (j == i) continue;
                const Facet& fj = *c[j].facet;
                const int kj = c[j].feature.index;
                switch (c[j].feature.type) {
                case FacetFeature::Face:
                    if (hasVertex(fj, p, tol)) keep[i] = false;
                    break;
                case FacetFeature::Edge:
                    if (same(fj.v[kj], p, tol) || same(fj.v[(kj + 1) % 3], p, tol)) keep[i] = false;
                    break;
                case FacetFeature::Vertex:
                    if ((c[j].depth > c[i].depth || (c[j].depth == c[i].depth && j < i)) &&
                        same(fj.v[kj], p, tol))
                        keep[i] = false;
                    break;
                }
            }
            break;
        }
        case FacetFeature::Face:
            break;
            break;
        }
    }
    // Rule 4: one contact for the plane of coplanar neighbours whose normal it has.
    auto along = [](const Vector3r& a, const Vector3r& b) {
        return a.cross(b).norm() <= 1e-9 && a.dot(b) > 0;
    };
    auto shareVertex = [&](const Facet& f, const Facet& g) {
        return hasVertex(g, f.v[0], tol) || hasVertex(g, f.v[1], tol) || hasVertex(g, f.v[2], tol);
    };
    for (int i = 0; i < count; ++i) {
        if (!keep[i]) continue;
        const Vector3r Ni = facetNormal(*c[i].facet);
        if (Ni.cross(c[i].normal).norm() > 1e-9) continue;
        for (int j = 0; j < i && keep[i]; ++j)
            if (keep[j] && along(c[i].normal, c[j].normal) &&
                facetNormal(*c[j].facet).cross(c[j].normal).norm() <= 1e-9 &&
                shareVertex(*c[i].facet, *c[j].facet))
                keep[i] = false;
    }
}

} // namespace pe
