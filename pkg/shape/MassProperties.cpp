#include "shape/MassProperties.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace pe {

namespace {
// Octant with semi-axes (a, b, c) signed by s: volume pi/6 abc (eq 5), first moments V * 3/8 s D (eq 7),
// second moments: integral of x_i^2 = V D_i^2 / 5, of x_i x_j = s_i s_j D_i^2 D_j^2 D_k / 15 (eq 27).
struct Octant {
    Real V;
    Vector3r first;
    Matrix3r second;
};

Octant octantMoments(const Vector3r& D, const Vector3r& s) {
    Octant o;
    const Real abc = D.prod();
    o.V = M_PI / 6 * abc;
    o.first = o.V * 3.0 / 8.0 * s.cwiseProduct(D);
    for (int i = 0; i < 3; ++i)
        o.second(i, i) = o.V * D[i] * D[i] / 5;
    for (int i = 0; i < 3; ++i)
        for (int j = i + 1; j < 3; ++j)
            o.second(i, j) = o.second(j, i) = s[i] * s[j] * D[i] * D[j] * abc / 15;
    return o;
}

template <class F> void forEachOctant(const PolyEllipsoid& shape, F&& f) {
    for (int k = 0; k < 8; ++k) {
        const Vector3r s((k & 1) ? -1 : 1, (k & 2) ? -1 : 1, (k & 4) ? -1 : 1);
        f(octantMoments(shape.octantAxes(s), s));
    }
}
} // namespace

Matrix3r secondMomentsAboutCentre(const PolyEllipsoid& shape) {
    Matrix3r S = Matrix3r::Zero();
    forEachOctant(shape, [&](const Octant& o) { S += o.second; });
    return S;
}

MassProperties massProperties(const PolyEllipsoid& shape) {
    Real V = 0;
    Vector3r first = Vector3r::Zero();
    Matrix3r S = Matrix3r::Zero();
    forEachOctant(shape, [&](const Octant& o) {
        V += o.V;
        first += o.first;
        S += o.second;
    });
    return massPropertiesFromMoments(V, first, S);
}

MassProperties massPropertiesFromMoments(Real V, const Vector3r& first, const Matrix3r& S) {
    MassProperties m;
    m.volume = V;
    m.centroid = first / V;
    // Parallel-axis theorem: second moments about the centroid lose V d d^T.
    const Matrix3r Sc = S - V * m.centroid * m.centroid.transpose();
    m.inertia = Sc.trace() * Matrix3r::Identity() - Sc;
    Eigen::SelfAdjointEigenSolver<Matrix3r> es(m.inertia);
    m.principalInertia = es.eigenvalues();
    Matrix3r R = es.eigenvectors();
    if (R.determinant() < 0) R.col(2) = -R.col(2);
    m.principalOrientation = Eigen::Quaterniond(R).normalized();
    return m;
}

} // namespace pe
