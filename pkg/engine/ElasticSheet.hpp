#pragma once
// ElasticSheet: a thin elastic membrane as linear triangles (constant-strain membrane elements), its
// nodes integrated in compiled code with YADE's NewtonIntegrator convention. No bending stiffness.
//
// Element: total-Lagrangian constant-strain triangle, St Venant-Kirchhoff in plane stress. Each
// triangle keeps its reference shape in a 2D frame of its own reference plane (Dm, the 2x2 matrix
// of its edge vectors there, and its inverse); the deformation gradient is the 3x2 map
// F = [x1 - x0, x2 - x0] Dm^-1, the Green strain E = (F^T F - I) / 2, the second Piola stress
// resultant S = D E with the plane-stress sheet stiffness
//     D = Et / (1 - nu^2) [[1, nu, 0], [nu, 1, 0], [0, 0, (1 - nu) / 2]]   (Voigt, shear 2 E_12)
// and the nodal forces f_a = -A0 F S grad N_a (A0 the reference area), which are minus the gradient
// of the stored energy A0 E:D:E / 2.
// Why total-Lagrangian and not corotational: F^T F is unchanged by any rigid rotation of the current
// triangle, so a rotated unstressed sheet carries exactly zero strain, with no rotation to extract
// (a corotational element needs a polar decomposition or an edge-aligned frame per triangle and per
// step, and is objective only as far as that frame is). The forces are objective for the same
// reason: rotating the current configuration rotates F, hence f, and leaves S alone. The element is
// exact for any homogeneous deformation (the patch test), and hyperelastic, so an undamped run
// conserves energy up to the integrator's error.
// Pressure: uniform, on the current faces, a third of -p * (area vector) on each node; over a closed
// surface the area vectors sum to zero and the moments to zero, so the pressure has no resultant.
// Integration: YADE's NewtonIntegrator: a = F / m, each component scaled by
// (1 - damping * sign(a_i (v_i + a_i dt / 2))) with v the stored (half-step) velocity, so the sign is
// that of the on-step velocity; v += a dt; x += v dt. Clamped nodes move by x += v dt with the
// velocity the caller sets (a YADE body with all DOFs blocked), and report the sheet's force on
// them as a reaction.
//
// References: J. Bonet and R. D. Wood, Nonlinear Continuum Mechanics for Finite Element Analysis,
// 2nd ed., Cambridge 2008, ch. 6 (total-Lagrangian formulation, St Venant-Kirchhoff) and 7.4
// (membranes); E. Sifakis and J. Barbic, FEM simulation of 3D deformable solids, SIGGRAPH 2012
// course notes, section 4 (F = Ds Dm^-1, f = -A0 P Dm^-T); P. A. Cundall, Distinct element models
// of rock and soil structure, 1987, and YADE's NewtonIntegrator (non-viscous damping).
//
// Failure modes:
// - No bending stiffness and no wrinkling model: a membrane in compression has no stiffness against
//   folding, so a sheet that goes slack between particles folds (as the gridpfacet membrane does);
//   the contacts and the pressure must keep it in tension.
// - St Venant-Kirchhoff softens in large compression (the nominal stress of a uniaxial stretch
//   lambda peaks at lambda = 1 / sqrt(3) and falls to zero as lambda -> 0): a triangle squashed
//   past that can invert; the sheet does not detect inversion. Fine for the small strains of a
//   confining membrane; not a rubber model for large stretch.
// - The time step estimate holds at the reference configuration of an unstressed sheet: tension
//   adds geometric stiffness of order (tension / Et) of the elastic one.
// - Explicit integration: stable only below criticalTimeStep() (undamped, linear); the caller
//   chooses dt.
#include "base/Types.hpp"

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <vector>

namespace pe {

class ElasticSheet {
  public:
    // nodes: reference positions [m], also the initial current ones (velocities zero); triangles:
    // node index triples, wound consistently (an edge shared by two triangles is run through in
    // opposite directions); masses: lumped node masses [kg], one per node; sheetStiffness: Young's
    // modulus times thickness, Et [N/m] (> 0); poisson: nu [-] in (-1, 0.5). Throws
    // std::invalid_argument naming the value that is wrong.
    ElasticSheet(std::vector<Vector3r> nodes, std::vector<std::array<int, 3>> triangles,
                 std::vector<Real> masses, Real sheetStiffness, Real poisson);

    int numNodes() const { return int(x_.size()); }
    int numTriangles() const { return int(elements_.size()); }
    Real sheetStiffness() const { return et_; } // Et [N/m]
    Real poisson() const { return nu_; }        // nu [-]
    const std::array<int, 3>& triangle(int t) const { return elements_[checkTriangle(t)].n; }
    const std::vector<Vector3r>& referencePositions() const { return X_; } // [m]
    const std::vector<Vector3r>& positions() const { return x_; }          // current [m]
    const std::vector<Vector3r>& velocities() const { return v_; }         // at the last half step [m/s]
    const std::vector<Real>& masses() const { return m_; }                 // [kg]
    // Total force on each node [N] from the last computeForces() (or step()): internal, pressure
    // and external; on a clamped node, the force the sheet and the loads exert on its support.
    const std::vector<Vector3r>& forces() const { return f_; }

    // A clamped node is not integrated: it moves by its velocity (x += v dt), which the caller sets,
    // or the caller sets its position each step (end rings following platens).
    void setFixed(int node, bool fixed);
    bool isFixed(int node) const { return fixed_[checkNode(node)] != 0; }
    void setPosition(int node, const Vector3r& x); // [m]
    // The current positions become the reference (unstressed) ones, as a membrane made to the shape
    // it was moved to; velocities are kept. Throws std::invalid_argument if a triangle degenerated.
    void resetReference();
    void setVelocity(int node, const Vector3r& v); // [m/s]

    // Uniform pressure [Pa] on the front of the faces (the side their area vectors, by winding, point
    // to): each face takes -pressure * its current area vector, a third on each node. cylinderSheet
    // winds outward, so a cell pressure p > 0 pushes it inward, an internal pressure p is -p.
    void setPressure(Real pressure);
    Real pressure() const { return p_; }
    // +1 if every triangle's area vector points away from the axis through axisPoint along axisDir,
    // -1 if every one points towards it; throws std::invalid_argument if they disagree or one is
    // seen edge-on (engine/Membrane.hpp's outwardSense, triangle by triangle). Lets a caller decide
    // the sign of setPressure at set-up from an axis, as the gridpfacet membrane does.
    int windingSense(const Vector3r& axisPoint, const Vector3r& axisDir) const;

    // NewtonIntegrator's damping [-], in [0, 1).
    void setDamping(Real damping);
    Real damping() const { return damping_; }

    // External forces for the next computeForces()/step() [N], summed; step() clears them.
    void addNodeForce(int node, const Vector3r& force);
    // A force on triangle t applied at point (a contact's point): node k takes w_k force, with w the
    // weights of the closest point of the triangle (engine/Membrane.hpp's triangleWeights), which
    // keeps the resultant, and the moment about any point for a point on the triangle. The nodes
    // carry no torque: a point off the plane loses the moment of its offset (the PFacet radius
    // lever of splitOnNodes).
    void addFacetForce(int t, const Vector3r& point, const Vector3r& force);

    // forces() = external + internal + pressure at the current positions.
    void computeForces();
    // One step of dt [s] (> 0): computeForces(), then every free node is integrated and every
    // clamped node moved by its velocity; the external forces are cleared.
    void step(Real dt);

    Real elasticEnergy() const; // sum of A0 E:D:E / 2 at the current positions [J]
    Real kineticEnergy() const; // sum of m v^2 / 2 with the stored (half-step) velocities [J]

    // Cauchy stress resultant of triangle t now [N/m]: F S F^T / J with J the area ratio, a
    // symmetric tensor in the global frame, in the triangle's current plane.
    Matrix3r elementStress(int t) const;
    struct CylinderStress {
        Real hoop = 0, axial = 0; // area-weighted means of e_t.n.e_t and d.n.d [N/m], tension positive
    };
    // Mean hoop and axial stress resultants of the sheet taken as a cylinder about the axis through
    // axisPoint along axisDir (the hoop direction e_t at each triangle's centroid).
    CylinderStress cylinderStress(const Vector3r& axisPoint, const Vector3r& axisDir) const;

    // Critical time step estimate [s]: 2 min over free nodes of sqrt(m / k_eff), k_eff the row sum
    // of the norms of the node's stiffness blocks at the reference configuration (a Gershgorin bound
    // on the largest eigenvalue of M^-1 K, so the estimate is at or below the true critical step of
    // the undamped linearised leapfrog; sqrt(m / k_eff) alone is half of it). Infinity if every node
    // is clamped.
    Real criticalTimeStep() const;

    // The whole sheet as text (engine/StateText.hpp: every double in hexadecimal, so a checkpoint
    // resumes on the same bits): triangles, masses, Et, nu, pressure, damping, and per node its
    // reference and current position, velocity, last force and clamp (ElasticSheetText.cpp).
    std::string stateToText() const;
    // The sheet a stateToText() text describes. Throws std::invalid_argument naming the record of a
    // corrupt text, or the value the constructor refuses.
    static std::shared_ptr<ElasticSheet> fromText(const std::string& text);

  private:
    struct Element {
        std::array<int, 3> n;  // node indices
        Eigen::Matrix2d dmInv; // inverse of the reference edge matrix in the reference plane [1/m]
        Real area0;            // reference area [m^2]
    };
    int checkNode(int node) const;
    int checkTriangle(int t) const;
    // F of element e at the current positions (3x2).
    Eigen::Matrix<Real, 3, 2> deformationGradient(const Element& e) const;
    // S (Voigt: S11, S22, S12) for the Green strain of F.
    Eigen::Vector3d secondPiola(const Eigen::Matrix<Real, 3, 2>& F, Eigen::Vector3d* strain = nullptr) const;

    std::vector<Vector3r> X_, x_, v_, f_, fext_;
    std::vector<Real> m_;
    std::vector<char> fixed_;
    std::vector<Element> elements_;
    Real et_, nu_;
    Real c11_, c12_, c33_; // plane-stress D: Et/(1-nu^2), nu Et/(1-nu^2), Et/(2(1+nu)) [N/m]
    Real p_ = 0;           // [Pa]
    Real damping_ = 0;     // [-]
};

} // namespace pe
