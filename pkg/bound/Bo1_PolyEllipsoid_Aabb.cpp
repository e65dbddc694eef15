#include "bound/Bo1_PolyEllipsoid_Aabb.hpp"

namespace pe {

Aabb Bo1_PolyEllipsoid_Aabb::go(const PolyEllipsoid& shape, const Vector3r& pos,
                                const Eigen::Quaterniond& ori, Real margin) {
    // Row i of R is R^T e_i: the global axis seen from the shape frame.
    const Matrix3r R = ori.toRotationMatrix();
    Aabb box;
    for (int i = 0; i < 3; ++i) {
        const Vector3r d = R.row(i).transpose();
        box.max[i] = pos[i] + shape.supportFunction(d) + margin;
        box.min[i] = pos[i] - shape.supportFunction(-d) - margin;
    }
    return box;
}

} // namespace pe
