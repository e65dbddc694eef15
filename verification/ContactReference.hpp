#pragma once
// Verification reference for PE-PE contact geometry (tests and benchmark only, never on a hot path).
//
// Computed differently from Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom: in long double, in global
// coordinates, by brute force over a Fibonacci grid of directions (the global search), whose best
// well-separated points, plus any starts the caller knows, are refined by a long-double Newton on the
// sphere (3x3 global Hessians, absolute-eigenvalue modification, backtracking). Returns the lowest
// minimum found and the lowest one at a clearly different direction, so that callers can tell a
// well-posed normal from an ambiguous one.
#include "geom/ScGeom.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace pe::reference {

using LD = long double;
using V3 = Eigen::Matrix<LD, 3, 1>;
using M3 = Eigen::Matrix<LD, 3, 3>;

struct Body {
    std::array<LD, 6> a;
    M3 R; // shape -> global
    V3 c;
};

inline Body makeBody(const PolyEllipsoid& s, const Pose& p) {
    Body b;
    for (int i = 0; i < 6; ++i)
        b.a[i] = s.semiAxes()[i];
    const Eigen::Quaternion<LD> q(p.ori.w(), p.ori.x(), p.ori.y(), p.ori.z());
    b.R = q.normalized().toRotationMatrix();
    b.c = p.centre.cast<LD>();
    return b;
}

// Support function of body b (about its centre) at global unit n, with support point s (global, from
// the centre) and Hessian H (global, 3x3) of the degree-1 extension.
inline LD support(const Body& b, const V3& n, V3& s, M3& H) {
    const V3 u = b.R.transpose() * n;
    const V3 D(u[0] > 0 ? b.a[0] : b.a[1], u[1] > 0 ? b.a[2] : b.a[3], u[2] > 0 ? b.a[4] : b.a[5]);
    const V3 D2 = D.cwiseProduct(D);
    const LD h = std::sqrt(D2.dot(u.cwiseProduct(u)));
    const V3 sl = D2.cwiseProduct(u) / h;
    s = b.R * sl;
    const M3 Hl = (M3(D2.asDiagonal()) - sl * sl.transpose()) / h;
    H = b.R * Hl * b.R.transpose();
    return h;
}

struct Point {
    LD g;
    V3 n, p1, p2; // touching points, global
    LD lambdaMin; // smallest eigenvalue of the Riemannian Hessian at n [length]
};

inline Point evaluate(const Body& b1, const Body& b2, const V3& n, M3* hess = nullptr) {
    V3 s1, s2;
    M3 H1, H2;
    const LD h1 = support(b1, n, s1, H1);
    const LD h2 = support(b2, V3(-n), s2, H2);
    Point p;
    p.n = n;
    p.g = h1 + h2 - n.dot(b2.c - b1.c);
    p.p1 = b1.c + s1;
    p.p2 = b2.c + s2;
    p.lambdaMin = 0;
    if (hess) *hess = H1 + H2;
    return p;
}

// Long-double Newton on the sphere from n0.
inline Point refine(const Body& b1, const Body& b2, V3 n) {
    n.normalize();
    M3 H;
    Point p = evaluate(b1, b2, n, &H);
    for (int it = 0; it < 200; ++it) {
        const V3 t1 = n.unitOrthogonal(), t2 = n.cross(t1);
        const V3 grad = p.p1 - p.p2;
        const Eigen::Matrix<LD, 2, 1> gt(grad.dot(t1), grad.dot(t2));
        Eigen::Matrix<LD, 2, 2> Ht;
        Ht << t1.dot(H * t1) - p.g, t1.dot(H * t2), t2.dot(H * t1), t2.dot(H * t2) - p.g;
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix<LD, 2, 2>> es(Ht);
        const LD lmax = std::max(std::abs(es.eigenvalues()[0]), std::abs(es.eigenvalues()[1]));
        Eigen::Matrix<LD, 2, 1> x = Eigen::Matrix<LD, 2, 1>::Zero();
        for (int k = 0; k < 2; ++k) {
            const auto v = es.eigenvectors().col(k);
            x -= v * (v.dot(gt) / std::max(std::abs(es.eigenvalues()[k]), LD(1e-9) * lmax + LD(1e-300)));
        }
        p.lambdaMin = es.eigenvalues()[0];
        const LD xn = x.norm();
        if (xn < 1e-17L) break;
        if (xn > 0.5L) x *= 0.5L / xn;
        LD alpha = 1;
        Point q;
        M3 Hq;
        bool ok = false;
        for (int k = 0; k < 60; ++k) {
            q = evaluate(b1, b2, V3((n + alpha * (x[0] * t1 + x[1] * t2)).normalized()), &Hq);
            if (q.g <= p.g + LD(1e-4) * alpha * gt.dot(x) || (xn < 1e-7L && q.g <= p.g + 1e-17L)) {
                ok = true;
                break;
            }
            alpha *= 0.5L;
        }
        if (!ok) break;
        n = q.n;
        p = q;
        H = Hq;
    }
    return p;
}

inline const std::vector<V3>& fibonacciGrid(int count) {
    static std::vector<V3> grid;
    if (static_cast<int>(grid.size()) != count) {
        grid.clear();
        const LD golden = 3.88322207745093315485L; // pi (3 - sqrt 5)
        for (int i = 0; i < count; ++i) {
            const LD z = 1 - (2 * i + 1) / LD(count);
            const LD r = std::sqrt(1 - z * z);
            grid.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
        }
    }
    return grid;
}

struct Result {
    Point best;
    Point second; // lowest minimum more than 1e-3 rad from best (g = +inf if none found)
};

// Signed distance of the pair; starts are extra directions (global) to refine besides the grid's.
inline Result signedDistance(const PolyEllipsoid& s1, const Pose& p1, const PolyEllipsoid& s2, const Pose& p2,
                             const std::vector<Vector3r>& starts = {}, int gridPoints = 4000,
                             int refined = 8) {
    const Body b1 = makeBody(s1, p1), b2 = makeBody(s2, p2);
    const auto& grid = fibonacciGrid(gridPoints);
    std::vector<std::pair<LD, int>> vals(grid.size());
    for (size_t i = 0; i < grid.size(); ++i)
        vals[i] = {evaluate(b1, b2, grid[i]).g, static_cast<int>(i)};
    std::sort(vals.begin(), vals.end());
    std::vector<V3> seeds;
    for (const auto& s : starts)
        seeds.push_back(s.cast<LD>().normalized());
    int picked = 0;
    for (size_t i = 0; i < vals.size() && picked < refined; ++i) {
        const V3& n = grid[vals[i].second];
        bool near = false;
        for (int j = static_cast<int>(starts.size()); j < static_cast<int>(seeds.size()); ++j)
            if (seeds[j].dot(n) > std::cos(0.15L)) near = true;
        if (near) continue;
        seeds.push_back(n);
        ++picked;
    }
    std::vector<Point> mins;
    for (const auto& s : seeds)
        mins.push_back(refine(b1, b2, s));
    std::sort(mins.begin(), mins.end(), [](const Point& a, const Point& b) { return a.g < b.g; });
    Result r;
    r.best = mins.front();
    r.second.g = INFINITY;
    for (size_t i = 1; i < mins.size(); ++i)
        if (mins[i].n.dot(r.best.n) < std::cos(1e-3L)) {
            r.second = mins[i];
            break;
        }
    return r;
}

inline Real angle(const Vector3r& a, const V3& b) {
    const V3 x = a.cast<LD>().normalized();
    return static_cast<Real>(std::atan2(x.cross(b).norm(), x.dot(b)));
}

} // namespace pe::reference
