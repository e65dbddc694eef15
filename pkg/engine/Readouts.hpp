#pragma once
// What a YADE script would otherwise read from O.interactions: stress, fabric, coordination number,
// unbalanced force. Each sums over the engine's real contacts in pair order, so a read-out is the
// same bits on any thread count. Under an ownership (a scene split by yade.mpy, engine/Ownership.hpp)
// each counts what this rank counts: a particle's side of a contact on the particle's rank, a pair
// (fabric, coordination, contact forces) on its counting rank, so that the ranks' sums (the *Sums
// forms) add up to the whole scene's, each cross-rank pair once.
#include "engine/PolyEllipsoidEngine.hpp"

#include <vector>

namespace pe {

// Love-Weber stress of the poly-ellipsoids, (1/V) sum over their contacts of force (x) branch
// (sigma_ij = f_i l_j, YADE's utils.getStress order), with branch from each particle's centroid to
// the contact point and force the one on that particle [force/length^2]. Compression negative, as
// YADE's. For a pair of particles this is YADE's (1/V) sum f2 (x) (x1 - x2); contacts with
// boundaries count their particle's side only, so the boundaries' reactions close the balance.
Matrix3r loveWeberStress(const PolyEllipsoidEngine& e, Real volume);

// Fabric tensor (1/Nc) sum n (x) n over the Nc real contacts between two poly-ellipsoids (Satake's,
// YADE's utils.fabricTensor restricted to particle pairs); zero when there are none [-].
Matrix3r fabricTensor(const PolyEllipsoidEngine& e, int* count = nullptr);

// Coordination number of the poly-ellipsoids, YADE's utils.avgNumInteractions over them [-]: with
// n_b the real contacts of particle b with other poly-ellipsoids (and, withBoundaries, with anything
// else the engine handles: walls, boxes, facets, spheres), Z = sum n_b / N over the N poly-ellipsoids;
// skipFree: Thornton's (sum n_b - N1) / (N - N0 - N1), N0 and N1 the particles with no and with one
// contact. NaN when the denominator is 0.
Real coordinationNumber(const PolyEllipsoidEngine& e, bool withBoundaries, bool skipFree);

// What coordinationNumber is made of, over this rank's particles: sum n_b, N, N0, N1.
struct CoordinationCounts {
    long sum = 0, N = 0, N0 = 0, N1 = 0;
};
CoordinationCounts coordinationCounts(const PolyEllipsoidEngine& e, bool withBoundaries);
// coordinationNumber from counts (summed over ranks or not).
Real coordinationFromCounts(const CoordinationCounts& c, bool skipFree);

// YADE's utils.unbalancedForce [-]: the mean (useMaxForce: the largest) of |resultant| over the
// given bodies, over the mean |normal + shear force| of the real contacts (boundary contacts
// included, as YADE's O.interactions holds them). The caller makes the resultants as YADE does:
// O.forces of each dynamic body plus its mass times NewtonIntegrator.gravity. NaN without bodies or
// contacts.
Real unbalancedForce(const PolyEllipsoidEngine& e, const std::vector<Vector3r>& resultants, bool useMaxForce);

// What unbalancedForce is made of: sum and largest |resultant| over the given bodies and their
// number, sum |force| over the real contacts this rank counts and their number.
struct UnbalancedSums {
    Real sumF = 0, maxF = 0, sumC = 0;
    long nF = 0, nC = 0;
};
UnbalancedSums unbalancedSums(const PolyEllipsoidEngine& e, const std::vector<Vector3r>& resultants);
// unbalancedForce from sums (summed over ranks, maxF the largest, or not).
Real unbalancedFromSums(const UnbalancedSums& s, bool useMaxForce);

} // namespace pe
