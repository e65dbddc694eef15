#include "geom/Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom.hpp"

#include "geom/PointDistance.hpp"
#include "geom/PosedAngularPolyEllipsoid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace pe {

namespace {

// A mesh vertex has at most 6 neighbours (4 at the octahedron's own vertices).
constexpr int maxNeighbours = 8;
// First-order conditions to this relative rounding count as met: an edge's multiplier mu against its
// length, a face's barycentric coordinates. A violation this small moves the minimum by a distance of
// its order times the edge, the depth by its square.
constexpr Real kktTolerance = 1e-10;
// A point of a cone's boundary: its constraint's value below this (relative to the constraint's length,
// an angle) [rad]; the cone solver stops within ~1e-8 of the boundary it runs into.
constexpr Real onBoundaryAngle = 1e-7;

// Everything in A's shape frame: B's vertices y_j relative to A's centre.
struct Frame {
    const PolyEllipsoid& a;
    const AngularPolyEllipsoid& b;
    Matrix3r M; // B's shape frame to A's
    Vector3r t; // B's centre [length]
    Vector3r y(int j) const { return t + M * b.vertex(j); }
    // The vertex minimising n . y (the support of B along -n), climbing from hint.
    int lowest(const Vector3r& n, int hint) const {
        if (hint >= b.vertexCount()) hint = -1;
        return b.supportVertex(-(M.transpose() * n), hint);
    }
    Real g(const Vector3r& n, int j) const { return a.supportFunction(n) - n.dot(y(j)); }
};

enum class Next { Done, Vertex, Edge, Face, Separated, Failed };

// What a feature's sub-problem found: its minimum (n, g) and where the walk goes from there.
struct Outcome {
    Next next = Next::Failed;
    Vector3r n = Vector3r::UnitX();
    Real g = 0;
    AngularFeature feature = AngularFeature::Vertex; // of the minimum found (Done)
    int v[3] = {-1, -1, -1};                         // its vertices (Done), or the next feature's
};

struct Walker {
    const Frame& f;
    Real stopBelow;
    int iterations = 0;

    // The two vertices l with faces (j, k, l): B's mesh is a closed triangulation, so exactly two.
    bool edgeFaces(int j, int k, int* l) const {
        const OctahedronMesh& m = f.b.mesh();
        const int *nj = m.neighbours(j), *nk = m.neighbours(k);
        int found = 0;
        for (int p = 0; p < m.neighbourCount(j); ++p)
            for (int q = 0; q < m.neighbourCount(k); ++q)
                if (nj[p] == nk[q]) {
                    if (found == 2) return false;
                    l[found++] = nj[p];
                }
        return found == 2;
    }
    // Outward unit normal of B's face (j, k, l), A's frame.
    Vector3r faceNormal(int j, int k, int l) const {
        const Vector3r yj = f.y(j);
        Vector3r nf = (f.y(k) - yj).cross(f.y(l) - yj);
        if (nf.dot(yj - f.t) < 0) nf = -nf;
        return nf.normalized();
    }

    Outcome vertex(int j, const Vector3r& n0) {
        const OctahedronMesh& m = f.b.mesh();
        const int* nb = m.neighbours(j);
        const int cnt = m.neighbourCount(j);
        Outcome o;
        if (cnt > maxNeighbours) return o;
        const Vector3r yj = f.y(j);
        Vector3r c[maxNeighbours];
        for (int i = 0; i < cnt; ++i)
            c[i] = f.y(nb[i]) - yj;
        const SupportGap r = minimizeSupportGap(f.a, yj, n0, c, cnt, stopBelow);
        iterations += r.iterations;
        if (!r.converged) return o;
        o.n = r.m;
        o.g = r.phi;
        o.v[0] = j;
        if (r.stopped) {
            o.next = Next::Separated;
            return o;
        }
        if (!r.onBoundary) {
            o.next = Next::Done;
            o.feature = AngularFeature::Vertex;
            return o;
        }
        // On the boundary: the edges whose arcs it lies on (two at a corner, a face's normal) each
        // give the closed cone's boundary minimum there; the lowest decides.
        int active[maxNeighbours], na = 0, least = 0;
        Real leastValue = INFINITY;
        for (int i = 0; i < cnt; ++i) {
            const Real s = c[i].dot(r.m) / c[i].norm();
            if (s <= onBoundaryAngle) active[na++] = i;
            if (s < leastValue) leastValue = s, least = i;
        }
        if (na == 0) active[na++] = least;
        Outcome best;
        for (int q = 0; q < na; ++q) {
            const Outcome e = edge(j, nb[active[q]]);
            if (e.next == Next::Failed) return e;
            if (e.next == Next::Separated) return e;
            if (best.next == Next::Failed || e.g < best.g) best = e;
        }
        return best;
    }

    Outcome edge(int j, int k) {
        Outcome o;
        int l[2];
        if (!edgeFaces(j, k, l)) return o;
        const Vector3r yj = f.y(j), e = f.y(k) - yj;
        const Real L = e.norm();
        const Vector3r u = -faceNormal(j, k, l[0]), v2 = -faceNormal(j, k, l[1]);
        const Real cosT = u.dot(v2);
        Vector3r w = v2 - cosT * u;
        const Real sinT = w.norm();
        if (!(sinT > 0)) return o;
        w /= sinT;
        const Real thetaMax = std::atan2(sinT, cosT);
        const SupportGap r = minimizeSupportGapOnArc(f.a, yj, u, w, 0, thetaMax, 9, stopBelow);
        iterations += r.iterations;
        if (!r.converged) return o;
        o.n = r.m;
        o.g = r.phi;
        o.v[0] = j;
        o.v[1] = k;
        if (r.stopped) {
            o.next = Next::Separated;
            return o;
        }
        if (r.theta <= 0 || r.theta >= thetaMax) {
            // At an end of the arc: that face's normal (exactly, not the arc's rounding of it).
            o.next = Next::Face;
            o.v[2] = r.theta <= 0 ? l[0] : l[1];
            return o;
        }
        const Real mu = e.dot(f.a.support(r.m) - yj) / L;
        if (mu < -kktTolerance * L) {
            o.next = Next::Vertex;
            o.v[1] = -1;
        } else if (mu > (1 + kktTolerance) * L) {
            o.next = Next::Vertex;
            o.v[0] = k;
            o.v[1] = -1;
        } else {
            o.next = Next::Done;
            o.feature = AngularFeature::Edge;
        }
        return o;
    }

    Outcome face(int j, int k, int l) {
        Outcome o;
        const Vector3r nf = faceNormal(j, k, l);
        o.n = -nf;
        const int v[3] = {j, k, l};
        const Vector3r y[3] = {f.y(j), f.y(k), f.y(l)};
        const Vector3r s = f.a.support(o.n);
        o.g = f.a.supportFunction(o.n) - o.n.dot(y[0]);
        if (o.g < stopBelow) {
            o.next = Next::Separated;
            o.v[0] = j;
            return o;
        }
        // s projected into the face's plane, its barycentric coordinates there.
        const Vector3r q = s - nf * nf.dot(s - y[0]);
        const Vector3r n2 = (y[1] - y[0]).cross(y[2] - y[0]);
        const Real area2 = n2.squaredNorm();
        Real bc[3];
        for (int i = 0; i < 3; ++i)
            bc[i] = (y[(i + 2) % 3] - y[(i + 1) % 3]).cross(q - y[(i + 1) % 3]).dot(n2) / area2;
        if (bc[0] >= -kktTolerance && bc[1] >= -kktTolerance && bc[2] >= -kktTolerance) {
            o.next = Next::Done;
            o.feature = AngularFeature::Face;
            std::copy(v, v + 3, o.v);
            return o;
        }
        // Outside: the steepest descent leaves towards the triangle's point nearest q, which lies on its
        // boundary; the nearest of the three sides' nearest points, an end of a side being a vertex.
        Real best = INFINITY;
        for (int i = 0; i < 3; ++i) {
            const Vector3r p0 = y[i], d = y[(i + 1) % 3] - y[i];
            const Real tt = std::clamp(d.dot(q - p0) / d.squaredNorm(), Real(0), Real(1));
            const Real dist = (p0 + tt * d - q).squaredNorm();
            if (!(dist < best)) continue;
            best = dist;
            o.v[2] = -1;
            if (tt <= 0 || tt >= 1) {
                o.next = Next::Vertex;
                o.v[0] = v[tt <= 0 ? i : (i + 1) % 3];
                o.v[1] = -1;
            } else {
                o.next = Next::Edge;
                o.v[0] = v[i];
                o.v[1] = v[(i + 1) % 3];
            }
        }
        return o;
    }
};

// The deep overlaps' extra starts: a Fibonacci set of unit directions, taken in A's frame.
constexpr int numStartDirections = 64;
const Vector3r* startDirections() {
    static const auto table = [] {
        std::array<Vector3r, numStartDirections> d;
        const Real golden = M_PI * (3 - std::sqrt(Real(5)));
        for (int i = 0; i < numStartDirections; ++i) {
            const Real z = 1 - 2 * (i + Real(0.5)) / numStartDirections, r = std::sqrt(1 - z * z);
            d[i] = Vector3r(r * std::cos(golden * i), r * std::sin(golden * i), z);
        }
        return d;
    }();
    return table.data();
}

std::uint64_t featureKey(Next type, const int* v) {
    int s[3] = {v[0], type == Next::Vertex ? -1 : v[1], type == Next::Face ? v[2] : -1};
    std::sort(s, s + 3);
    return (std::uint64_t(type) << 60) | (std::uint64_t(s[0] + 1) << 40) | (std::uint64_t(s[1] + 1) << 20) |
           std::uint64_t(s[2] + 1);
}

} // namespace

SmoothAngularMtd smoothAngularMtd(const PolyEllipsoid& a, const Pose& pa, const AngularPolyEllipsoid& b,
                                  const Pose& pb, const AngularContactWarm* warm,
                                  const AngularSmoothParams& prm) {
    SmoothAngularMtd out;
    const Matrix3r Ra = pa.ori.normalized().toRotationMatrix(), Rb = pb.ori.normalized().toRotationMatrix();
    const Vector3r dG = pb.centre - pa.centre;
    const Frame f{a, b, Ra.transpose() * Rb, Ra.transpose() * dG};
    const Real scale = std::min(a.minSemiAxis(), *std::min_element(b.semiAxes().begin(), b.semiAxes().end()));
    const Real stopBelow = prm.stopWhenSeparated ? Real(-1e-13) * scale : -INFINITY;
    const Real progress = Real(1e-13) * scale; // a decrease of g that is not rounding [length]

    Vector3r n0;
    int j0 = -1;
    const bool haveWarm = warm && warm->valid && warm->normal.allFinite() && warm->normal.squaredNorm() > 0;
    if (prm.stopWhenSeparated) {
        // Bounding spheres apart, then a separating plane along the warm normal or the centre line:
        // first with B's circumscribing smooth support (no climb), then with B's own.
        const PosedAngularPolyEllipsoid pB(b, pb.centre, pb.ori);
        const Real rSum = a.maxSemiAxis() + pB.radius();
        if (dG.squaredNorm() > rSum * rSum) {
            const Real dist = dG.norm();
            out.normal = dG / dist;
            out.depth = rSum - dist;
            out.separated = out.converged = true;
            return out;
        }
        Vector3r n = haveWarm ? warm->normal : dG;
        if (n.squaredNorm() > 0) {
            n.normalize();
            const Vector3r nA = Ra.transpose() * n;
            const Real hA = a.supportFunction(nA);
            const Real gs = hA + pB.smoothSupport(-n) - n.dot(dG);
            if (gs < 0) {
                out.normal = n;
                out.depth = gs;
                out.separated = out.converged = true;
                return out;
            }
            const int j = f.lowest(nA, haveWarm ? warm->vertex[1] : -1);
            const Real g = hA - nA.dot(f.y(j));
            if (g < 0) {
                out.normal = n;
                out.depth = g;
                out.vertices[0] = j;
                out.separated = out.converged = true;
                return out;
            }
            if (haveWarm) n0 = nA, j0 = j;
        }
    }

    // One walk from (n, j) into res; false if it did not converge.
    Walker w{f, stopBelow};
    const auto walk = [&](Vector3r n, int j, SmoothAngularMtd& res) {
        std::uint64_t seen[130];
        Real seenAt[130]; // g where each feature was last entered
        const int maxSteps = std::min(prm.maxFeatureSteps, 128);
        int nSeen = 0;
        Outcome cur = w.vertex(j, n);
        Outcome best = cur;
        for (int step = 0;; ++step) {
            if (cur.next == Next::Failed) return false;
            if (cur.next != Next::Done && cur.next != Next::Separated && cur.g < best.g) best = cur;
            if (cur.next == Next::Done || cur.next == Next::Separated) break;
            const std::uint64_t key = featureKey(cur.next, cur.v);
            const int q = int(std::find(seen, seen + nSeen, key) - seen);
            if (q < nSeen && !(cur.g < seenAt[q] - progress)) {
                // A feature again with no lower g than when it was last entered: rounding ties it with
                // the one that sent the walk there, and no feature lowers g by more than that. The
                // lowest point found is the minimum. (Entered again lower, it is solved again from
                // there: a cone solve stops at the first boundary point it meets, its arc's minimum
                // may send the walk back inside.)
                cur = best;
                cur.next = Next::Done;
                break;
            }
            if (step >= maxSteps) return false;
            if (q < nSeen) {
                seenAt[q] = cur.g;
            } else {
                seen[nSeen] = key;
                seenAt[nSeen++] = cur.g;
            }
            res.steps = step + 1;
            if (cur.next == Next::Vertex)
                cur = w.vertex(cur.v[0], cur.n);
            else if (cur.next == Next::Edge)
                cur = w.edge(cur.v[0], cur.v[1]);
            else
                cur = w.face(cur.v[0], cur.v[1], cur.v[2]);
        }
        // g with B's own support at the answer (the feature's vertices, to rounding): a true value.
        const int jj = f.lowest(cur.n, cur.v[0]);
        const Real g = f.g(cur.n, jj);
        if (cur.next == Next::Separated) {
            if (!(g < 0)) return false;
            res.separated = true;
            res.vertices[0] = jj;
        } else {
            res.feature = cur.feature;
            std::copy(cur.v, cur.v + 3, res.vertices);
            if (res.vertices[0] < 0) res.vertices[0] = jj;
        }
        res.normal = Ra * cur.n;
        res.depth = g;
        res.witnessA = pa.centre + Ra * a.support(cur.n);
        res.witnessB = res.witnessA - g * res.normal;
        res.converged = true;
        return true;
    };

    bool ok = false;
    if (haveWarm) {
        if (j0 < 0) {
            n0 = (Ra.transpose() * warm->normal).normalized();
            j0 = f.lowest(n0, warm->vertex[1]);
        }
        ok = walk(n0, j0, out);
    }
    if (!ok) {
        // Cold: the MTD of B and A's inscribed polytope.
        const AngularPolyEllipsoid standIn(a.semiAxes(), prm.standInLevel);
        const PosedAngularPolyEllipsoid sa(standIn, pa.centre, pa.ori), sb(b, pb.centre, pb.ori);
        PolytopeMtdParams mp;
        mp.contactPoint = ContactPointRule::WitnessMidpoint;
        const PolytopeMtd r = convexPolytopeMtd(sa, sb, mp);
        Vector3r n = r.converged ? r.normal : dG;
        if (!(n.squaredNorm() > 0)) n = Vector3r::UnitX();
        n0 = (Ra.transpose() * n).normalized();
        j0 = f.lowest(n0, r.converged ? r.warm.vertex[1] : -1);
        out = SmoothAngularMtd();
        ok = walk(n0, j0, out);
        if (ok && !out.separated && out.depth > prm.deepOverlap * scale) {
            // Deep: rival local minima, closer in value than the stand-in's error, may lie elsewhere.
            // Walks from the lowest of a fixed set of directions too (0.3 rad apart from each other and
            // from the answer), the lowest minimum kept.
            const Vector3r* dirs = startDirections();
            Real val[numStartDirections];
            int hint = out.vertices[0];
            for (int k = 0; k < numStartDirections; ++k) {
                hint = f.lowest(dirs[k], hint);
                val[k] = f.g(dirs[k], hint);
            }
            bool used[numStartDirections] = {};
            Vector3r done[8];
            int nDone = 0;
            done[nDone++] = Ra.transpose() * out.normal;
            for (int run = 0; run < std::min(prm.deepStarts, 7); ++run) {
                int pick = -1;
                for (int k = 0; k < numStartDirections; ++k) {
                    if (used[k] || (pick >= 0 && !(val[k] < val[pick]))) continue;
                    bool near = false;
                    for (int q = 0; q < nDone && !near; ++q)
                        near = done[q].dot(dirs[k]) > std::cos(Real(0.3));
                    if (!near)
                        pick = k;
                    else
                        used[k] = true;
                }
                if (pick < 0) break;
                used[pick] = true;
                done[nDone++] = dirs[pick];
                SmoothAngularMtd other;
                if (!walk(dirs[pick], f.lowest(dirs[pick], hint), other)) {
                    ok = false;
                    break;
                }
                done[nDone - 1] = Ra.transpose() * other.normal;
                if (!other.separated && other.depth < out.depth) {
                    other.steps += out.steps;
                    out = other;
                }
            }
        }
    }
    out.iterations = w.iterations;
    out.converged = ok;
    return out;
}

bool Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(const PolyEllipsoid& s1, const Pose& p1,
                                                       const AngularPolyEllipsoid& s2, const Pose& p2,
                                                       AngularContactWarm* warm,
                                                       const AngularSmoothParams& prm, ScGeom& out) {
    const SmoothAngularMtd r = smoothAngularMtd(s1, p1, s2, p2, warm, prm);
    out.converged = r.converged;
    out.iterations = r.iterations;
    out.patchArea = 0;
    if (!r.converged) return false;
    out.normal = r.normal;
    out.penetrationDepth = r.depth;
    if (warm) {
        warm->valid = true;
        warm->normal = r.normal;
        if (r.vertices[0] >= 0) warm->vertex = {-1, r.vertices[0]};
    }
    if (!(r.depth > 0)) return false;
    out.contactPoint = (r.witnessA + r.witnessB) / 2;
    out.branch1 = out.contactPoint - p1.centroid;
    out.branch2 = out.contactPoint - p2.centroid;
    return true;
}

bool Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom::goSwapped(const AngularPolyEllipsoid& s1, const Pose& p1,
                                                              const PolyEllipsoid& s2, const Pose& p2,
                                                              AngularContactWarm* warm,
                                                              const AngularSmoothParams& prm, ScGeom& out) {
    AngularContactWarm w;
    if (warm && warm->valid) {
        w.valid = true;
        w.normal = -warm->normal;
        w.vertex = {-1, warm->vertex[0]};
    }
    const bool touching = go(s2, p2, s1, p1, warm ? &w : nullptr, prm, out);
    out.normal = -out.normal;
    std::swap(out.branch1, out.branch2);
    if (warm && w.valid) {
        warm->valid = true;
        warm->normal = -w.normal;
        warm->vertex = {w.vertex[1], -1};
    }
    return touching;
}

} // namespace pe
