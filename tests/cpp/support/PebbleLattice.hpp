#pragma once
// A seeded scene shared by the engine tests: pebbles close enough that many touch.
#include "engine/PolyEllipsoidEngine.hpp"
#include "support/RandomShapes.hpp"

namespace pe::test {

// n random pebbles (semi-axes 0.5..1) on a lattice of side x side columns, pitch 1.6, jittered by 0.1,
// with random orientations, velocities and spins, above a wall at z = 0 facing +z (added last).
inline void addPebbleLattice(PolyEllipsoidEngine& e, int material, int n, int side, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < n; ++k) {
        const int slot = e.addPolyEllipsoid(k, randomShape(rng, 0.5, 1.0), material, 1.0);
        BodyState st;
        st.pos = Vector3r(1.6 * (k % side), 1.6 * ((k / side) % side), 0.9 + 1.6 * (k / (side * side))) +
                 0.1 * Vector3r(u(rng), u(rng), u(rng));
        st.ori = randomRotation(rng);
        st.vel = Vector3r(u(rng), u(rng), u(rng));
        st.angVel = Vector3r(u(rng), u(rng), u(rng));
        e.setState(slot, st);
    }
    const int w = e.addWall(n, 2, 1, material);
    e.setState(w, BodyState());
}

} // namespace pe::test
