#include "engine/ElasticSheet.hpp"

#include "engine/Membrane.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace pe {

namespace {
using Matrix32 = Eigen::Matrix<Real, 3, 2>;

// A triangle is refused as degenerate below this area over its longest edge squared (an
// equilateral one has sqrt(3)/4 = 0.43).
constexpr Real minShape = 1e-8;

std::string str(Real v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}

Real sign(Real v) {
    return Real((v > 0) - (v < 0));
}
} // namespace

ElasticSheet::ElasticSheet(std::vector<Vector3r> nodes, std::vector<std::array<int, 3>> triangles,
                           std::vector<Real> masses, Real sheetStiffness, Real poisson)
    : X_(std::move(nodes)), m_(std::move(masses)), et_(sheetStiffness), nu_(poisson) {
    if (!(std::isfinite(et_) && et_ > 0))
        throw std::invalid_argument("ElasticSheet: sheetStiffness = " + str(et_) + " must be > 0 [N/m]");
    if (!(nu_ > -1 && nu_ < 0.5))
        throw std::invalid_argument("ElasticSheet: poisson = " + str(nu_) + " must be in (-1, 0.5)");
    const int n = int(X_.size());
    if (n < 3) throw std::invalid_argument("ElasticSheet: nodes: " + std::to_string(n) + " given, need >= 3");
    for (int i = 0; i < n; ++i)
        if (!X_[i].allFinite())
            throw std::invalid_argument("ElasticSheet: node " + std::to_string(i) +
                                        " position is not finite");
    if (int(m_.size()) != n)
        throw std::invalid_argument("ElasticSheet: masses: " + std::to_string(m_.size()) + " given for " +
                                    std::to_string(n) + " nodes");
    for (int i = 0; i < n; ++i)
        if (!(std::isfinite(m_[i]) && m_[i] > 0))
            throw std::invalid_argument("ElasticSheet: mass of node " + std::to_string(i) + " = " +
                                        str(m_[i]) + " must be > 0 [kg]");
    if (triangles.empty()) throw std::invalid_argument("ElasticSheet: triangles: none given");
    elements_.reserve(triangles.size());
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        const std::array<int, 3>& tri = triangles[t];
        const std::string name = "ElasticSheet: triangle " + std::to_string(t);
        for (int k = 0; k < 3; ++k)
            if (tri[k] < 0 || tri[k] >= n)
                throw std::invalid_argument(name + ": node index " + std::to_string(tri[k]) +
                                            " out of range [0, " + std::to_string(n) + ")");
        if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0])
            throw std::invalid_argument(name + ": repeats a node");
        const Vector3r d1 = X_[tri[1]] - X_[tri[0]], d2 = X_[tri[2]] - X_[tri[0]];
        const Vector3r normal = d1.cross(d2);
        const Real area = 0.5 * normal.norm();
        const Real longest = std::max({d1.squaredNorm(), d2.squaredNorm(), (d2 - d1).squaredNorm()});
        if (!(area > minShape * longest))
            throw std::invalid_argument(name + " is degenerate (area " + str(area) + " m^2)");
        // The reference plane's frame: e1 along the first edge, e2 in the plane, towards node 2.
        const Vector3r e1 = d1.normalized(), e2 = normal.normalized().cross(e1);
        Eigen::Matrix2d dm;
        dm << e1.dot(d1), e1.dot(d2), e2.dot(d1), e2.dot(d2);
        elements_.push_back({tri, dm.inverse(), area});
    }
    // Consistent winding: every directed edge at most once (a shared edge run through both ways).
    std::vector<std::pair<int, int>> edges;
    edges.reserve(3 * elements_.size());
    for (const Element& e : elements_)
        for (int k = 0; k < 3; ++k)
            edges.emplace_back(e.n[k], e.n[(k + 1) % 3]);
    std::sort(edges.begin(), edges.end());
    const auto dup = std::adjacent_find(edges.begin(), edges.end());
    if (dup != edges.end())
        throw std::invalid_argument("ElasticSheet: triangles: edge " + std::to_string(dup->first) + " -> " +
                                    std::to_string(dup->second) +
                                    " is run through twice the same way (inconsistent winding, or more "
                                    "than two triangles on an edge)");
    const Real c = et_ / (1 - nu_ * nu_);
    c11_ = c;
    c12_ = nu_ * c;
    c33_ = 0.5 * (1 - nu_) * c;
    x_ = X_;
    v_.assign(n, Vector3r::Zero());
    f_.assign(n, Vector3r::Zero());
    fext_.assign(n, Vector3r::Zero());
    fixed_.assign(n, 0);
}

int ElasticSheet::checkNode(int node) const {
    if (node < 0 || node >= numNodes())
        throw std::invalid_argument("ElasticSheet: node " + std::to_string(node) + " out of range [0, " +
                                    std::to_string(numNodes()) + ")");
    return node;
}

int ElasticSheet::checkTriangle(int t) const {
    if (t < 0 || t >= numTriangles())
        throw std::invalid_argument("ElasticSheet: triangle " + std::to_string(t) + " out of range [0, " +
                                    std::to_string(numTriangles()) + ")");
    return t;
}

void ElasticSheet::setFixed(int node, bool fixed) {
    fixed_[checkNode(node)] = fixed;
}

void ElasticSheet::resetReference() {
    std::vector<Element> next = elements_;
    for (std::size_t t = 0; t < next.size(); ++t) {
        Element& e = next[t];
        const Vector3r d1 = x_[e.n[1]] - x_[e.n[0]], d2 = x_[e.n[2]] - x_[e.n[0]];
        const Vector3r normal = d1.cross(d2);
        const Real area = 0.5 * normal.norm();
        const Real longest = std::max({d1.squaredNorm(), d2.squaredNorm(), (d2 - d1).squaredNorm()});
        if (!(area > minShape * longest))
            throw std::invalid_argument("ElasticSheet: resetReference: triangle " + std::to_string(t) +
                                        " is degenerate (area " + str(area) + " m^2)");
        const Vector3r e1 = d1.normalized(), e2 = normal.normalized().cross(e1);
        Eigen::Matrix2d dm;
        dm << e1.dot(d1), e1.dot(d2), e2.dot(d1), e2.dot(d2);
        e.dmInv = dm.inverse();
        e.area0 = area;
    }
    elements_ = std::move(next);
    X_ = x_;
}

void ElasticSheet::setPosition(int node, const Vector3r& x) {
    if (!x.allFinite())
        throw std::invalid_argument("ElasticSheet: position of node " + std::to_string(node) +
                                    " is not finite");
    x_[checkNode(node)] = x;
}

void ElasticSheet::setVelocity(int node, const Vector3r& v) {
    if (!v.allFinite())
        throw std::invalid_argument("ElasticSheet: velocity of node " + std::to_string(node) +
                                    " is not finite");
    v_[checkNode(node)] = v;
}

void ElasticSheet::setPressure(Real pressure) {
    if (!std::isfinite(pressure))
        throw std::invalid_argument("ElasticSheet: pressure = " + str(pressure) + " must be finite [Pa]");
    p_ = pressure;
}

int ElasticSheet::windingSense(const Vector3r& axisPoint, const Vector3r& axisDir) const {
    if (!(axisPoint.allFinite() && axisDir.allFinite() && axisDir.norm() > 0))
        throw std::invalid_argument("ElasticSheet: windingSense: the axis point and a non-zero direction "
                                    "must be finite");
    int sense = 0;
    for (int t = 0; t < numTriangles(); ++t) {
        const std::array<int, 3>& n = elements_[t].n;
        const int s = outwardSense({x_[n[0]], x_[n[1]], x_[n[2]]}, axisPoint, axisDir);
        if (s == 0)
            throw std::invalid_argument("ElasticSheet: windingSense: triangle " + std::to_string(t) +
                                        " is seen edge-on from the axis");
        if (sense != 0 && s != sense)
            throw std::invalid_argument("ElasticSheet: windingSense: triangle " + std::to_string(t) +
                                        " winds the other way from triangle 0");
        sense = s;
    }
    return sense;
}

void ElasticSheet::setDamping(Real damping) {
    if (!(damping >= 0 && damping < 1))
        throw std::invalid_argument("ElasticSheet: damping = " + str(damping) + " must be in [0, 1)");
    damping_ = damping;
}

void ElasticSheet::addNodeForce(int node, const Vector3r& force) {
    if (!force.allFinite())
        throw std::invalid_argument("ElasticSheet: force on node " + std::to_string(node) + " is not finite");
    fext_[checkNode(node)] += force;
}

void ElasticSheet::addFacetForce(int t, const Vector3r& point, const Vector3r& force) {
    const std::array<int, 3>& n = elements_[checkTriangle(t)].n;
    if (!(point.allFinite() && force.allFinite()))
        throw std::invalid_argument("ElasticSheet: force on triangle " + std::to_string(t) +
                                    ": point and force must be finite");
    const Vector3r w = triangleWeights(point, {x_[n[0]], x_[n[1]], x_[n[2]]});
    for (int k = 0; k < 3; ++k)
        fext_[n[k]] += w[k] * force;
}

Matrix32 ElasticSheet::deformationGradient(const Element& e) const {
    Matrix32 ds;
    ds.col(0) = x_[e.n[1]] - x_[e.n[0]];
    ds.col(1) = x_[e.n[2]] - x_[e.n[0]];
    return ds * e.dmInv;
}

Eigen::Vector3d ElasticSheet::secondPiola(const Matrix32& F, Eigen::Vector3d* strain) const {
    // Green strain from the columns' dot products (F^T F - I) / 2.
    const Real e11 = 0.5 * (F.col(0).squaredNorm() - 1), e22 = 0.5 * (F.col(1).squaredNorm() - 1);
    const Real e12 = 0.5 * F.col(0).dot(F.col(1));
    if (strain) *strain = Eigen::Vector3d(e11, e22, e12);
    return Eigen::Vector3d(c11_ * e11 + c12_ * e22, c12_ * e11 + c11_ * e22, c33_ * 2 * e12);
}

void ElasticSheet::computeForces() {
    const int n = numNodes();
    for (int i = 0; i < n; ++i)
        f_[i] = fext_[i];
    const Real p3 = p_ / 3;
    for (const Element& e : elements_) {
        const Vector3r d1 = x_[e.n[1]] - x_[e.n[0]], d2 = x_[e.n[2]] - x_[e.n[0]];
        Matrix32 ds;
        ds.col(0) = d1;
        ds.col(1) = d2;
        const Matrix32 F = ds * e.dmInv;
        const Eigen::Vector3d s = secondPiola(F);
        Eigen::Matrix2d S;
        S << s[0], s[2], s[2], s[1];
        // H = -A0 P Dm^-T: the forces on nodes 1 and 2; node 0 takes minus their sum.
        const Matrix32 H = (-e.area0) * (F * S) * e.dmInv.transpose();
        Vector3r f1 = H.col(0), f2 = H.col(1);
        Vector3r f0 = -(f1 + f2);
        if (p_ != 0) {
            const Vector3r fp = (-0.5 * p3) * d1.cross(d2);
            f0 += fp;
            f1 += fp;
            f2 += fp;
        }
        f_[e.n[0]] += f0;
        f_[e.n[1]] += f1;
        f_[e.n[2]] += f2;
    }
}

void ElasticSheet::step(Real dt) {
    if (!(std::isfinite(dt) && dt > 0))
        throw std::invalid_argument("ElasticSheet: step: dt = " + str(dt) + " must be > 0 [s]");
    computeForces();
    const int n = numNodes();
    const Real d = damping_;
    for (int i = 0; i < n; ++i) {
        if (!fixed_[i]) {
            Vector3r a = f_[i] / m_[i];
            if (d != 0)
                for (int k = 0; k < 3; ++k)
                    a[k] *= 1 - d * sign(a[k] * (v_[i][k] + 0.5 * dt * a[k]));
            v_[i] += dt * a;
        }
        x_[i] += dt * v_[i];
        fext_[i].setZero();
    }
}

Real ElasticSheet::elasticEnergy() const {
    Real w = 0;
    for (const Element& e : elements_) {
        Eigen::Vector3d E;
        const Eigen::Vector3d s = secondPiola(deformationGradient(e), &E);
        w += 0.5 * e.area0 * (s[0] * E[0] + s[1] * E[1] + 2 * s[2] * E[2]);
    }
    return w;
}

Real ElasticSheet::kineticEnergy() const {
    Real k = 0;
    for (int i = 0; i < numNodes(); ++i)
        k += 0.5 * m_[i] * v_[i].squaredNorm();
    return k;
}

Matrix3r ElasticSheet::elementStress(int t) const {
    const Element& e = elements_[checkTriangle(t)];
    const Matrix32 F = deformationGradient(e);
    const Eigen::Vector3d s = secondPiola(F);
    Eigen::Matrix2d S;
    S << s[0], s[2], s[2], s[1];
    // J: current over reference area, sqrt(det F^T F).
    const Real J = std::sqrt((F.transpose() * F).determinant());
    return F * S * F.transpose() / J;
}

ElasticSheet::CylinderStress ElasticSheet::cylinderStress(const Vector3r& axisPoint,
                                                          const Vector3r& axisDir) const {
    if (!(axisPoint.allFinite() && axisDir.allFinite() && axisDir.norm() > 0))
        throw std::invalid_argument("ElasticSheet: cylinderStress: the axis point and a non-zero direction "
                                    "must be finite");
    const Vector3r d = axisDir.normalized();
    Real hoop = 0, axial = 0, area = 0;
    for (int t = 0; t < numTriangles(); ++t) {
        const std::array<int, 3>& n = elements_[t].n;
        Vector3r r = (x_[n[0]] + x_[n[1]] + x_[n[2]]) / 3 - axisPoint;
        r -= r.dot(d) * d;
        if (!(r.norm() > 0)) continue; // a centroid on the axis has no hoop direction
        const Vector3r et = d.cross(r).normalized();
        const Real a = 0.5 * (x_[n[1]] - x_[n[0]]).cross(x_[n[2]] - x_[n[0]]).norm();
        const Matrix3r s = elementStress(t);
        hoop += a * et.dot(s * et);
        axial += a * d.dot(s * d);
        area += a;
    }
    CylinderStress out;
    if (area > 0) {
        out.hoop = hoop / area;
        out.axial = axial / area;
    }
    return out;
}

Real ElasticSheet::criticalTimeStep() const {
    // The largest eigenvalue of D (engineering shear): Et/(1-nu) for nu >= 0, Et/(1+nu) below.
    const Real dMax = et_ / (1 - std::abs(nu_));
    // ||B_a||^2 = largest eigenvalue of B_a^T B_a = |g|^2 + |g_x g_y|, g the shape function gradient.
    std::vector<Real> k(numNodes(), 0);
    for (const Element& e : elements_) {
        const Eigen::Vector2d g1 = e.dmInv.row(0).transpose(), g2 = e.dmInv.row(1).transpose();
        const std::array<Eigen::Vector2d, 3> g{-(g1 + g2), g1, g2};
        std::array<Real, 3> b;
        for (int a = 0; a < 3; ++a)
            b[a] = std::sqrt(g[a].squaredNorm() + std::abs(g[a].x() * g[a].y()));
        const Real sum = b[0] + b[1] + b[2];
        for (int a = 0; a < 3; ++a)
            k[e.n[a]] += e.area0 * dMax * b[a] * sum;
    }
    Real dt = std::numeric_limits<Real>::infinity();
    for (int i = 0; i < numNodes(); ++i)
        if (!fixed_[i] && k[i] > 0) dt = std::min(dt, 2 * std::sqrt(m_[i] / k[i]));
    return dt;
}

} // namespace pe
