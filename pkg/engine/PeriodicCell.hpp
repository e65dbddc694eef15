#pragma once
// PeriodicCell: the periodic cell of a scene, with the meaning of YADE's Cell. The cell is the
// parallelepiped spanned by the columns of hSize (its base vectors), so a sheared cell is a general
// hSize; space repeats with period hSize * k for every integer vector k.
//
// Conventions (YADE's, so that numbers carry over): a point's fractional coordinates are
// hSize^-1 x; wrapping a point gives period = floor(hSize^-1 x) componentwise and the wrapped point
// x - hSize * period, whose fractional coordinates lie in [0, 1) (YADE's Cell::wrapShearedPt, which
// unshears, wraps along the base-vector lengths and shears back, is the same map). A contact between
// body 1 and an image of body 2 carries cellDist: body 2 is taken at pos2 + hSize * cellDist
// (YADE's Interaction::cellDist and Cell::intrShiftPos).
//
// The cell's matrix is public and may change every step (a deforming cell); nothing is cached.
#include "base/Types.hpp"

#include <Eigen/Core>
#include <Eigen/LU>

namespace pe {

struct PeriodicCell {
    // Columns are the cell's base vectors, global coordinates [length].
    Matrix3r hSize = Matrix3r::Identity();

    PeriodicCell() = default;
    // Throws std::invalid_argument (see check) for a degenerate or non-finite matrix.
    explicit PeriodicCell(const Matrix3r& hSize);

    // Throws std::invalid_argument naming the value unless every entry is finite and det(hSize) > 0
    // (a right-handed, non-degenerate cell; YADE also rejects zero volume).
    void check() const;

    // Cell volume det(hSize) [length^3].
    Real volume() const { return hSize.determinant(); }
    // Distance between the two faces of the cell that base vector k crosses, k = 0, 1, 2 [length]:
    // 1 / |row k of hSize^-1|. Equals the base-vector length for an orthogonal cell; it is what
    // limits the size of bodies, since a body wider than it would meet its own image.
    Vector3r widths() const;

    // Fractional coordinates hSize^-1 x [-] (x [length]).
    Vector3r fractional(const Vector3r& x) const { return hSize.inverse() * x; }
    // The image of x inside the cell [length]; period receives floor(hSize^-1 x), so that
    // x = wrapped + hSize * period exactly as YADE's Cell::wrapShearedPt(pt, period).
    Vector3r wrapPt(const Vector3r& x, Eigen::Vector3i& period) const;
    Vector3r wrapPt(const Vector3r& x) const {
        Eigen::Vector3i period;
        return wrapPt(x, period);
    }
    // Shift of body 2 for a pair with this cellDist [length] (YADE's Cell::intrShiftPos).
    Vector3r intrShiftPos(const Eigen::Vector3i& cellDist) const { return hSize * cellDist.cast<Real>(); }
};

} // namespace pe
