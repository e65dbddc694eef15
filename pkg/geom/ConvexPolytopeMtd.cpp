#include "geom/ConvexPolytopeMtd.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pe::detail {
namespace {

constexpr Real eps = std::numeric_limits<Real>::epsilon();
constexpr int maxEpaVertices = 4 + 256;
constexpr int maxEpaFaces = 1024;
constexpr int maxHeap = 2048;
constexpr int maxHorizon = 256;

// Rounding level of a CSO point's coordinates: what no tolerance can go below.
Real roundingOf(const CsoVertex& w) {
    return 64 * eps * (w.a.norm() + w.b.norm());
}

struct EpaFace {
    int v[3];       // counter-clockwise seen from outside
    int adj[3];     // face across edge k (v[k] -> v[k+1])
    int adjEdge[3]; // that edge's index in the neighbour
    Vector3r n;     // unit outward normal (zero if degenerate)
    Real d;         // n . v, the plane's distance from the origin
    int gen;        // bumped when the slot is reused, so stale heap entries are recognised
    bool live, degenerate;
};

struct HeapEntry {
    Real d;
    int face, gen;
};
bool heapAfter(const HeapEntry& x, const HeapEntry& y) {
    return x.d > y.d || (x.d == y.d && x.face > y.face);
}

// The expanding polytope, on fixed arrays (no allocation per call).
class Epa {
  public:
    std::array<CsoVertex, maxEpaVertices> vert;
    int nv = 0;
    std::array<EpaFace, maxEpaFaces> face;
    bool failed = false;

    int addVertex(const CsoVertex& w) {
        if (nv == maxEpaVertices) {
            failed = true;
            return -1;
        }
        vert[nv] = w;
        return nv++;
    }

    // The tetrahedron vert[0..3], each face wound outwards (away from the fourth vertex).
    void start() {
        static const int tri[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
        int f[4];
        for (int k = 0; k < 4; ++k) {
            int a = tri[k][0], b = tri[k][1], c = tri[k][2];
            const Vector3r m = (vert[b].w - vert[a].w).cross(vert[c].w - vert[a].w);
            if (m.dot(vert[k].w - vert[a].w) > 0) std::swap(b, c);
            f[k] = newFace(a, b, c);
        }
        // Each directed edge meets its reverse in one of the other faces.
        for (int i = 0; i < 4; ++i)
            for (int e = 0; e < 3; ++e)
                for (int j = 0; j < 4; ++j)
                    for (int g = 0; g < 3; ++g)
                        if (j != i && face[f[j]].v[g] == face[f[i]].v[(e + 1) % 3] &&
                            face[f[j]].v[(g + 1) % 3] == face[f[i]].v[e]) {
                            face[f[i]].adj[e] = f[j];
                            face[f[i]].adjEdge[e] = g;
                        }
    }

    // The live face nearest the origin, or -1.
    int nearest() {
        while (nh > 0) {
            std::pop_heap(heap.begin(), heap.begin() + nh, heapAfter);
            const HeapEntry h = heap[--nh];
            if (face[h.face].live && face[h.face].gen == h.gen) return h.face;
        }
        return -1;
    }

    // Replaces the faces that vertex wi sees (starting with f, which it must see) by a fan from wi.
    void expand(int f, int wi) {
        const Vector3r& w = vert[wi].w;
        nhz = 0;
        kill(f);
        visibleAbove = roundingOf(vert[wi]);
        for (int e = 0; e < 3 && !failed; ++e)
            silhouette(face[f].adj[e], face[f].adjEdge[e], w);
        if (failed || nhz < 3) {
            failed = true;
            return;
        }
        int made[maxHorizon];
        for (int k = 0; k < nhz; ++k) {
            const int g = horizon[k].first, eg = horizon[k].second;
            const int a = face[g].v[eg], b = face[g].v[(eg + 1) % 3];
            made[k] = newFace(b, a, wi);
            if (failed) return;
            face[made[k]].adj[0] = g;
            face[made[k]].adjEdge[0] = eg;
            face[g].adj[eg] = made[k];
            face[g].adjEdge[eg] = 0;
        }
        // Fan edge a -> w of one new face meets w -> b of the one whose b is that a.
        for (int i = 0; i < nhz; ++i) {
            int match = -1;
            for (int j = 0; j < nhz; ++j)
                if (face[made[j]].v[0] == face[made[i]].v[1]) {
                    if (match != -1) {
                        failed = true; // the horizon is not one simple loop
                        return;
                    }
                    match = j;
                }
            if (match == -1) {
                failed = true;
                return;
            }
            face[made[i]].adj[1] = made[match];
            face[made[i]].adjEdge[1] = 2;
            face[made[match]].adj[2] = made[i];
            face[made[match]].adjEdge[2] = 1;
        }
    }

    Real minFaceDistance = std::numeric_limits<Real>::infinity(); // of all faces made

  private:
    std::array<HeapEntry, maxHeap> heap;
    int nh = 0;
    std::array<int, maxEpaFaces> freeSlots;
    int nfree = 0, nf = 0;
    std::array<std::pair<int, int>, maxHorizon> horizon; // (face, edge) seen from the dead side
    int nhz = 0;
    // w sees a face only if above its plane by more than rounding: where w is coplanar with faces
    // (parallel faces of A and B make whole coplanar CSO facets), a rounding-level "visible" would
    // remove faces on both sides of the fan and leave new faces wound inwards.
    Real visibleAbove = 0;

    int newFace(int a, int b, int c) {
        int s;
        if (nfree > 0) {
            s = freeSlots[--nfree];
        } else if (nf < maxEpaFaces) {
            s = nf++;
            face[s].gen = 0;
        } else {
            failed = true;
            return 0;
        }
        EpaFace& F = face[s];
        ++F.gen;
        F.v[0] = a;
        F.v[1] = b;
        F.v[2] = c;
        F.live = true;
        const Vector3r e1 = vert[b].w - vert[a].w, e2 = vert[c].w - vert[a].w;
        const Vector3r m = e1.cross(e2);
        const Real len = m.norm();
        F.degenerate = !(len > 64 * eps * e1.norm() * e2.norm());
        if (F.degenerate) {
            F.n.setZero();
            F.d = std::numeric_limits<Real>::infinity();
            return s; // never nearest; removed as soon as a neighbour is
        }
        F.n = m / len;
        F.d = F.n.dot(vert[a].w + vert[b].w + vert[c].w) / 3;
        minFaceDistance = std::min(minFaceDistance, F.d);
        push({F.d, s, F.gen});
        return s;
    }

    void push(const HeapEntry& h) {
        if (nh == maxHeap) { // drop stale entries
            int k = 0;
            for (int i = 0; i < nh; ++i)
                if (face[heap[i].face].live && face[heap[i].face].gen == heap[i].gen) heap[k++] = heap[i];
            nh = k;
            std::make_heap(heap.begin(), heap.begin() + nh, heapAfter);
            if (nh == maxHeap) {
                failed = true;
                return;
            }
        }
        heap[nh++] = h;
        std::push_heap(heap.begin(), heap.begin() + nh, heapAfter);
    }

    void kill(int f) {
        face[f].live = false;
        freeSlots[nfree++] = f;
    }

    void silhouette(int g, int eg, const Vector3r& w) {
        if (failed || !face[g].live) return;
        const EpaFace& G = face[g];
        if (G.degenerate || G.n.dot(w) - G.d > visibleAbove) {
            kill(g);
            silhouette(G.adj[(eg + 1) % 3], G.adjEdge[(eg + 1) % 3], w);
            silhouette(G.adj[(eg + 2) % 3], G.adjEdge[(eg + 2) % 3], w);
        } else if (nhz == maxHorizon) {
            failed = true;
        } else {
            horizon[nhz++] = {g, eg};
        }
    }
};

// Unit normal of the triangle simplex s, on the origin's side (as -v, but not from v).
Vector3r towardOrigin(const GjkSimplex& s) {
    Vector3r m = (s.v[1].w - s.v[0].w).cross(s.v[2].w - s.v[0].w).normalized();
    return m.dot(s.v[0].w + s.v[1].w + s.v[2].w) > 0 ? Vector3r(-m) : m;
}

// Closest-feature finish for GJK ending on an edge or a vertex of A - B (s.n == 1 or 2, closest
// point v). The normal must lie in that feature's normal cone, or the support along it is another
// vertex, higher by (angle off the cone) x (edge length), and the certificate fails. -v/|v| is off by
// about eps |w| / |v| rad (v is a difference of O(|w|) numbers): nothing where the pair is apart by
// much, but far outside the cone a hair apart (|v| ~ 1e-12 |w|), where an edge's cone, a flat fan,
// is missed whatever the size of the error. So: the component along the edge is removed (the fan is
// orthogonal to it, and the edge's direction is exact to rounding), then each support vertex still
// above the feature along n gives a face of the cone, n is projected onto it (kept orthogonal to the
// edge), a few times. Every n of the cone gives h(n) = n . v_feature = -|v| cos(angle to v), the
// distance to rounding; the certificate in solveMtd checks the result, this only proposes it.
Vector3r closestFeatureNormal(const GjkSimplex& s, const Vector3r& v, CsoSupport& cso, Real tol) {
    Vector3r n = -v.normalized();
    if (s.n > 2) return n;
    Vector3r e = Vector3r::Zero();
    if (s.n == 2) {
        e = (s.v[1].w - s.v[0].w).normalized();
        const Vector3r m = n - e * e.dot(n);
        if (!(m.squaredNorm() > 0.25)) return n;
        n = m.normalized();
    }
    const Vector3r& p = s.v[0].w;
    for (int k = 0; k < 8; ++k) {
        CsoVertex w;
        cso(n, w);
        Vector3r g = w.w - p; // n . g > 0: w is above the feature along n
        if (!(n.dot(g) > tol)) break;
        g -= e * e.dot(g);
        const Real gg = g.squaredNorm();
        if (!(gg > 0)) break;
        const Vector3r m = n - g * (n.dot(g) / gg);
        if (!(m.squaredNorm() > 0.25)) break; // the cone is not near n: leave it to EPA
        n = m.normalized();
    }
    return n;
}

// Adds support points until the simplex is a tetrahedron of non-zero volume; false if A - B is flat.
bool blowUp(GjkSimplex& s, CsoSupport& cso, Real thickness) {
    while (s.n < 4) {
        Vector3r dirs[6];
        int nd = 0;
        if (s.n == 1) {
            for (int k = 0; k < 3; ++k) {
                dirs[nd++] = Vector3r::Unit(k);
                dirs[nd++] = -Vector3r::Unit(k);
            }
        } else if (s.n == 2) {
            const Vector3r e = s.v[1].w - s.v[0].w;
            int k = 0;
            for (int i = 1; i < 3; ++i)
                if (std::abs(e[i]) < std::abs(e[k])) k = i;
            const Vector3r d1 = e.cross(Vector3r::Unit(k)).normalized(), d2 = e.normalized().cross(d1);
            dirs[nd++] = d1;
            dirs[nd++] = -d1;
            dirs[nd++] = d2;
            dirs[nd++] = -d2;
        } else {
            const Vector3r m = (s.v[1].w - s.v[0].w).cross(s.v[2].w - s.v[0].w).normalized();
            dirs[nd++] = m;
            dirs[nd++] = -m;
        }
        Real best = 0;
        CsoVertex bestW{};
        for (int i = 0; i < nd; ++i) {
            CsoVertex w;
            cso(dirs[i], w);
            // Distance of w from the simplex's affine hull.
            Vector3r r = w.w - s.v[0].w;
            if (s.n == 2) {
                const Vector3r e = (s.v[1].w - s.v[0].w).normalized();
                r -= e * e.dot(r);
            } else if (s.n == 3) {
                r = dirs[0] * dirs[0].dot(r);
            }
            if (r.norm() > best) {
                best = r.norm();
                bestW = w;
            }
        }
        if (!(best > thickness)) return false;
        s.v[s.n++] = bestW;
    }
    return true;
}

// Distance from the origin to the faces of the expanding polytope that are coplanar with face f (to
// 1e-10 in the normals' cosine), a few dozen at most: an upper bound on the distance to A - B, since
// every face lies in it. f alone would do where the origin's foot lies in its own triangle; on a CSO
// facet triangulated by EPA into several, the foot may lie in a neighbour's.
Real facetDistance(const Epa& epa, int f) {
    constexpr int maxFaces = 64;
    int stack[maxFaces], seen[maxFaces], top = 0, nSeen = 0;
    stack[top++] = seen[nSeen++] = f;
    Real best = std::numeric_limits<Real>::infinity();
    const Vector3r& n = epa.face[f].n;
    while (top > 0) {
        const EpaFace& G = epa.face[stack[--top]];
        GjkSimplex t;
        t.n = 3;
        for (int k = 0; k < 3; ++k)
            t.v[k] = epa.vert[G.v[k]];
        best = std::min(best, closestToOrigin(t).norm());
        for (int k = 0; k < 3; ++k) {
            const int g = G.adj[k];
            if (!epa.face[g].live || epa.face[g].degenerate || !(epa.face[g].n.dot(n) >= 1 - 1e-10)) continue;
            if (std::find(seen, seen + nSeen, g) != seen + nSeen || nSeen == maxFaces) continue;
            stack[top++] = seen[nSeen++] = g;
        }
    }
    return best;
}

void witnessesOnFace(const Epa& epa, const EpaFace& f, PolytopeMtd& r) {
    const Vector3r p = f.d * f.n;
    const Vector3r &x0 = epa.vert[f.v[0]].w, &x1 = epa.vert[f.v[1]].w, &x2 = epa.vert[f.v[2]].w;
    const Real total = (x1 - x0).cross(x2 - x0).dot(f.n);
    const Real l0 = (x1 - p).cross(x2 - p).dot(f.n) / total, l1 = (x2 - p).cross(x0 - p).dot(f.n) / total;
    const Real l2 = 1 - l0 - l1;
    r.witness1 = l0 * epa.vert[f.v[0]].a + l1 * epa.vert[f.v[1]].a + l2 * epa.vert[f.v[2]].a;
    r.witness2 = l0 * epa.vert[f.v[0]].b + l1 * epa.vert[f.v[1]].b + l2 * epa.vert[f.v[2]].b;
}

// The origin is in A - B (or within rounding of it), inside or on the tetrahedron s.
// outside: the origin may be a hair outside A - B, where the nearest face's plane need not give the
// distance (the origin may face a hull edge): the answer must then be confirmed by the distance to
// that face's triangle (a lower bound on the signed depth, as the triangle is in A - B).
void runEpa(GjkSimplex& s, CsoSupport& cso, Real tol, Real scale, const PolytopeMtdParams& prm, bool outside,
            PolytopeMtd& r) {
    Epa epa;
    for (int i = 0; i < 4; ++i)
        epa.addVertex(s.v[i]);
    epa.start();
    for (int it = 1; it <= prm.maxEpaIterations && !epa.failed; ++it) {
        r.epaIterations = it;
        const int f = epa.nearest();
        if (f < 0) return;
        const EpaFace F = epa.face[f];
        // The origin clearly outside the nearest face (more than the hair solveMtd lets through):
        // rounding has broken the polytope's containment.
        if (F.d < -2e-6 * scale) return;
        CsoVertex w;
        cso(F.n, w);
        const Real h = F.n.dot(w.w), gap = h - F.d;
        bool known = false;
        for (int i = 0; i < epa.nv && !known; ++i)
            known = epa.vert[i].ia == w.ia && epa.vert[i].ib == w.ib;
        if (gap <= std::max(tol, roundingOf(w)) || known) {
            // A known vertex as support: F is a facet of A - B up to rounding, unless the gap says not.
            r.converged = gap <= std::max(tol, roundingOf(w));
            // With F.d >= 0 every face is at least as far: the origin is in the expanding polytope,
            // hence in A - B, and EPA's answer stands as it is.
            if (outside && F.d < 0)
                r.converged = r.converged && h + facetDistance(epa, f) <= std::max(tol, roundingOf(w));
            r.normal = F.n;
            r.depth = h;
            r.warm.vertex = {w.ia, w.ib};
            witnessesOnFace(epa, F, r);
            return;
        }
        const int wi = epa.addVertex(w);
        if (wi < 0) return;
        epa.expand(f, wi);
    }
}

} // namespace

PolytopeMtd solveMtd(CsoSupport& cso, const Vector3r& centreA, const Vector3r& centreB, Real scale,
                     const PolytopeMtdParams& prm, const PolytopeMtdWarm* warm) {
    PolytopeMtd r;
    const Real tol = prm.tolerance * scale;
    Vector3r d0 = warm && warm->valid ? warm->normal : Vector3r(centreB - centreA);
    if (!(d0.squaredNorm() > 0)) d0 = Vector3r::UnitX();
    GjkSimplex s;
    s.n = 1;
    cso(d0, s.v[0]);
    s.lambda[0] = 1;
    Vector3r v = s.v[0].w;
    bool inside = false, done = false;
    for (int it = 1; it <= prm.maxGjkIterations; ++it) {
        r.gjkIterations = it;
        const Real vv = v.squaredNorm();
        const Real rounding = roundingOf(s.v[0]);
        if (vv <= rounding * rounding) {
            inside = true; // the origin is on the simplex, to rounding: touching or overlapping
            break;
        }
        // Search along -v; where the closest point is inside a triangle, along the triangle's own
        // normal instead: the same direction, but exact to rounding of the vertices where |v| is
        // tiny (v itself then has a direction error of eps |w| / |v|, enough to pick the wrong one
        // of two nearly parallel faces).
        const Vector3r d = s.n == 3 ? towardOrigin(s) : Vector3r(-v / std::sqrt(vv));
        CsoVertex w;
        cso(d, w);
        // The upper bound on the distance minus GJK's lower bound; it only ends the loop early,
        // the certificate after the loop decides.
        const Real gap = d.dot(w.w) - (s.n == 3 ? d.dot(s.v[0].w) : -std::sqrt(vv));
        bool known = false;
        for (int i = 0; i < s.n && !known; ++i)
            known = s.v[i].ia == w.ia && s.v[i].ib == w.ib;
        if (gap <= rounding || known) {
            done = true;
            break;
        }
        s.v[s.n++] = w;
        const Vector3r vNew = closestToOrigin(s);
        if (s.n == 4) {
            inside = true;
            break;
        }
        const bool progress = vNew.squaredNorm() < vv;
        v = vNew;
        if (!progress) {
            done = true;
            break;
        }
    }
    r.iterations = r.gjkIterations;
    if (done) {
        if (s.n == 3) {
            const Vector3r m = towardOrigin(s);
            r.normal = m;
            r.depth = m.dot(s.v[0].w + s.v[1].w + s.v[2].w) / 3;
        } else {
            r.normal = closestFeatureNormal(s, v, cso, std::max(tol, roundingOf(s.v[0])));
            r.depth = -v.norm();
        }
        // Certificate: the true value lies between -|v| (v is a point of A - B) and the overlap h
        // along the normal (the least h over all directions is the signed depth); the reported
        // depth lies between them too.
        CsoVertex w;
        cso(r.normal, w);
        const Real h = r.normal.dot(w.w);
        r.converged = std::isfinite(h) && h + v.norm() <= std::max(tol, roundingOf(w));
        r.warm.vertex = {w.ia, w.ib};
        r.witness1 = r.witness2 = Vector3r::Zero();
        for (int i = 0; i < s.n; ++i) {
            r.witness1 += s.lambda[i] * s.v[i].a;
            r.witness2 += s.lambda[i] * s.v[i].b;
        }
    }
    // A hair apart (|v| at 1e-6 of the size or less) GJK can stall on rounding before its simplex is
    // the nearest facet; EPA's faces carry their own exact normals and work as well with the origin
    // a hair outside (the nearest face then has a small negative distance), so it finishes.
    const bool hair = done && !r.converged && v.norm() <= 1e-6 * scale;
    if (hair) {
        inside = true;
        const int gjkIterations = r.gjkIterations;
        r = PolytopeMtd{};
        r.gjkIterations = r.iterations = gjkIterations;
    }
    if (inside) {
        if (blowUp(s, cso, 1e-6 * scale)) runEpa(s, cso, tol, scale, prm, hair, r);

        r.iterations += r.epaIterations;
    }
    r.touching = r.converged && r.depth >= 0;
    r.warm.valid = r.converged;
    r.warm.normal = r.normal;
    return r;
}

} // namespace pe::detail
