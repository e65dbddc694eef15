#include "engine/PeriodicCell.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <random>
#include <stdexcept>
#include <string>

using namespace pe;

namespace {
Matrix3r shearedCell() {
    Matrix3r h;
    h << 2.0, 0.7, -0.4, //
        0.1, 1.5, 0.5,   //
        -0.2, 0.3, 3.0;
    return h;
}
} // namespace

TEST(PeriodicCell, WrapPtFollowsYadeConvention) {
    // period = floor(hSize^-1 x), wrapped = x - hSize * period, fractional coordinates in [0, 1).
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-20, 20);
    for (const Matrix3r& h : {Matrix3r(Vector3r(1.0, 2.0, 3.0).asDiagonal()), shearedCell()}) {
        const PeriodicCell cell(h);
        for (int k = 0; k < 2000; ++k) {
            const Vector3r x(u(rng), u(rng), u(rng));
            Eigen::Vector3i period;
            const Vector3r w = cell.wrapPt(x, period);
            const Vector3r s = h.inverse() * w;
            EXPECT_TRUE((s.array() >= -1e-12).all() && (s.array() < 1 + 1e-12).all()) << s.transpose();
            EXPECT_LT((w + h * period.cast<Real>() - x).norm(), 1e-12 * x.norm());
            EXPECT_LT((cell.wrapPt(x) - w).norm(), 1e-15);
            EXPECT_LT((cell.intrShiftPos(period) - (x - w)).norm(), 1e-12 * x.norm());
        }
    }
}

TEST(PeriodicCell, OrthogonalCellMatchesYadeWrapNum) {
    // YADE's Cell::wrapNum: period = floor(x / size), wrapped = x - period * size.
    const PeriodicCell cell(Vector3r(0.5, 2, 4).asDiagonal());
    Eigen::Vector3i p;
    const Vector3r w = cell.wrapPt(Vector3r(-0.1, 4.5, 12.0), p);
    EXPECT_EQ(p, Eigen::Vector3i(-1, 2, 3));
    EXPECT_NEAR(w[0], 0.4, 1e-15);
    EXPECT_NEAR(w[1], 0.5, 1e-15);
    EXPECT_NEAR(w[2], 0.0, 1e-15);
}

TEST(PeriodicCell, WidthsAreFaceDistances) {
    const PeriodicCell cell(shearedCell());
    const Matrix3r& h = cell.hSize;
    const Vector3r w = cell.widths();
    for (int k = 0; k < 3; ++k) {
        // Face crossed by base vector k is spanned by the other two; width = |a_k . n|.
        const Vector3r n = h.col((k + 1) % 3).cross(h.col((k + 2) % 3)).normalized();
        EXPECT_NEAR(w[k], std::abs(h.col(k).dot(n)), 1e-12);
    }
    EXPECT_NEAR(cell.volume(), h.determinant(), 1e-12);
    const PeriodicCell box(Vector3r(1, 2, 3).asDiagonal());
    EXPECT_LT((box.widths() - Vector3r(1, 2, 3)).norm(), 1e-15);
}

TEST(PeriodicCell, RejectsDegenerateCells) {
    Matrix3r flat = Matrix3r::Identity();
    flat.col(2) = flat.col(0) + flat.col(1);
    EXPECT_THROW(PeriodicCell{flat}, std::invalid_argument);
    Matrix3r left = Matrix3r::Identity();
    left(2, 2) = -1;
    try {
        PeriodicCell c(left);
        FAIL() << "left-handed cell accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("det = -1"), std::string::npos) << e.what();
    }
    Matrix3r nan = Matrix3r::Identity();
    nan(0, 1) = std::nan("");
    EXPECT_THROW(PeriodicCell{nan}, std::invalid_argument);
}
