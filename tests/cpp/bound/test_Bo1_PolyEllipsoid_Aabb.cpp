#include "bound/Bo1_PolyEllipsoid_Aabb.hpp"
#include "shape/Tessellation.hpp"
#include "support/RandomShapes.hpp"

#include <gtest/gtest.h>

using namespace pe;

TEST(Bo1_PolyEllipsoid_Aabb, ContainsMeshAndTouchesEveryFace) {
    std::mt19937_64 rng(17);
    const PolyEllipsoid s(1.0, 0.7, 0.6, 0.5, 0.5, 0.35);
    const TriangleMesh mesh = tessellate(s, 24);
    const Vector3r pos(0.3, -2, 5);
    for (int k = 0; k < 1000; ++k) {
        const Eigen::Quaterniond q = test::randomRotation(rng);
        const Aabb b = Bo1_PolyEllipsoid_Aabb::go(s, pos, q);
        const double tol = 1e-12 * s.maxSemiAxis();
        Vector3r lo = Vector3r::Constant(1e300), hi = -lo;
        for (const auto& v : mesh.vertices) {
            const Vector3r x = pos + q * v;
            ASSERT_TRUE(((x - b.min).array() >= -tol).all() && ((b.max - x).array() >= -tol).all());
            lo = lo.cwiseMin(x);
            hi = hi.cwiseMax(x);
        }
        // Each face is touched: by the support point of its direction, exactly on the surface.
        const Matrix3r R = q.toRotationMatrix();
        for (int i = 0; i < 3; ++i) {
            const Vector3r d = R.row(i).transpose();
            const Vector3r top = pos + q * s.support(d), bottom = pos + q * s.support(-d);
            EXPECT_NEAR(top[i], b.max[i], 1e-12 * s.maxSemiAxis());
            EXPECT_NEAR(bottom[i], b.min[i], 1e-12 * s.maxSemiAxis());
        }
        // Tight: the mesh comes close to each face (a mesh is inscribed, so from inside).
        EXPECT_LT((b.max - hi).maxCoeff(), 5e-3);
        EXPECT_LT((lo - b.min).maxCoeff(), 5e-3);
    }
}

TEST(Bo1_PolyEllipsoid_Aabb, IdentityRotationGivesSemiAxes) {
    const PolyEllipsoid s(1.0, 0.7, 0.6, 0.5, 0.5, 0.35);
    const Aabb b = Bo1_PolyEllipsoid_Aabb::go(s, Vector3r::Zero(), Eigen::Quaterniond::Identity(), 0.01);
    EXPECT_LT((b.max - Vector3r(1.01, 0.61, 0.51)).norm(), 1e-15);
    EXPECT_LT((b.min - Vector3r(-0.71, -0.51, -0.36)).norm(), 1e-15);
}
