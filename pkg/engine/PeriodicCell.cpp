#include "engine/PeriodicCell.hpp"

#include <Eigen/LU>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pe {

PeriodicCell::PeriodicCell(const Matrix3r& h) : hSize(h) {
    check();
}

void PeriodicCell::check() const {
    if (!hSize.allFinite()) {
        std::ostringstream msg;
        msg << "PeriodicCell: hSize has a non-finite entry:\n" << hSize;
        throw std::invalid_argument(msg.str());
    }
    const Real det = hSize.determinant();
    // Relative to the product of the base-vector lengths, so the test does not depend on units.
    const Real scale = hSize.col(0).norm() * hSize.col(1).norm() * hSize.col(2).norm();
    if (!(det > 1e-12 * scale)) {
        std::ostringstream msg;
        msg << "PeriodicCell: hSize must have det > 0 (non-degenerate, right-handed base vectors); det = "
            << det << " for hSize =\n"
            << hSize;
        throw std::invalid_argument(msg.str());
    }
}

Vector3r PeriodicCell::widths() const {
    const Matrix3r inv = hSize.inverse();
    return {1 / inv.row(0).norm(), 1 / inv.row(1).norm(), 1 / inv.row(2).norm()};
}

Vector3r PeriodicCell::wrapPt(const Vector3r& x, Eigen::Vector3i& period) const {
    const Vector3r s = hSize.inverse() * x;
    for (int k = 0; k < 3; ++k)
        period[k] = static_cast<int>(std::floor(s[k]));
    return x - hSize * period.cast<Real>();
}

} // namespace pe
