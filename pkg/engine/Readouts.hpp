#pragma once
// What a YADE script would otherwise read from O.interactions: stress, fabric, unbalanced force.
#include "engine/PolyEllipsoidEngine.hpp"

namespace pe {

// Love-Weber stress of the poly-ellipsoids, (1/V) sum over their contacts of branch (x) force, with
// branch from each particle's centroid to the contact point and force the one on that particle
// [force/length^2]. Compression negative, as YADE's utils.getStress. For a pair of particles this is
// the familiar -(1/V) sum l (x) f2 with l the centroid-to-centroid vector; contacts with boundaries
// count their particle's side only, so the boundaries' reactions close the balance.
Matrix3r loveWeberStress(const PolyEllipsoidEngine& e, Real volume);

// Fabric tensor (1/Nc) sum n (x) n over contacts between two poly-ellipsoids (Nc of them); zero
// when there are none [-].
Matrix3r fabricTensor(const PolyEllipsoidEngine& e, int* count = nullptr);

// YADE's unbalanced force for the poly-ellipsoids: mean |contact force sum + m g| over particles,
// over the mean contact force magnitude (YADE's utils.unbalancedForce) [-]; NaN without contacts.
Real unbalancedForce(const PolyEllipsoidEngine& e, const Vector3r& gravity);

} // namespace pe
