#include "geom/FacetContacts.hpp"

namespace pe {

namespace {

bool same(const Vector3r& a, const Vector3r& b, Real tol) { return (a - b).squaredNorm() <= tol * tol; }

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

bool shareEdge(const Facet& f, const Facet& g, Real tol) {
    for (int k = 0; k < 3; ++k)
        if (hasEdge(g, f.v[k], f.v[(k + 1) % 3], tol)) return true;
    return false;
}

} // namespace

void selectFacetContacts(const FacetContactRef* c, int count, bool* keep, Real tol) {
    for (int i = 0; i < count; ++i) keep[i] = true;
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
                if (c[j].feature.type == FacetFeature::Edge && (c[j].depth > c[i].depth || (c[j].depth == c[i].depth && j < i))) {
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
                    if ((c[j].depth > c[i].depth || (c[j].depth == c[i].depth && j < i)) && same(fj.v[kj], p, tol))
                        keep[i] = false;
                    break;
                }
            }
            break;
        }
        case FacetFeature::Face:
            for (int j = 0; j < i && keep[i]; ++j)
                if (keep[j] && c[j].feature.type == FacetFeature::Face && shareEdge(fi, *c[j].facet, tol) &&
                    c[i].normal.cross(c[j].normal).norm() <= 1e-9 && c[i].normal.dot(c[j].normal) > 0)
                    keep[i] = false;
            break;
        }
    }
}

} // namespace pe
