#include "engine/MeshContacts.hpp"

#include <algorithm>
#include <cmath>

namespace pe {

namespace {
// Moves the kept face contact k of an angular particle to the area centroid of the parts of its
// face patch that the coplanar face contacts dropped by the rule held (MeshContacts.hpp).
void mergeFaceParts(const std::vector<int>& group, const bool* keep, std::size_t k,
                    std::vector<EnginePair>& pairs, std::vector<EngineContact>& contacts,
                    const std::vector<Facet>& facets, std::vector<ContactForces>& forces, Real tol) {
    EngineContact& c = contacts[pairs[group[k]].contact];
    if (c.feature.type != FacetFeature::Face || !(c.geom.patchArea > 0)) return;
    const Vector3r& n = c.geom.normal;
    const Vector3r& x0 = facets[pairs[group[k]].b1].v[0];
    Real area = c.geom.patchArea;
    Vector3r moment = area * c.geom.contactPoint;
    for (std::size_t j = 0; j < group.size(); ++j) {
        if (keep[j]) continue;
        const EnginePair& q = pairs[group[j]];
        const EngineContact& d = contacts[q.contact];
        const bool sameFace = d.feature.type == FacetFeature::Face && d.geom.patchArea > 0 &&
                              (d.geom.normal - n).norm() < 1e-9 &&
                              std::abs(n.dot(facets[q.b1].v[0] - x0)) < tol;
        if (!sameFace) continue;
        area += d.geom.patchArea;
        moment += d.geom.patchArea * d.geom.contactPoint;
    }
    if (area == c.geom.patchArea) return;
    const Vector3r move = moment / area - c.geom.contactPoint;
    c.geom.contactPoint += move;
    c.geom.branch1 += move;
    c.geom.branch2 += move;
    c.geom.patchArea = area;
    // The force on body 1 is -force2, applied at the contact point.
    ContactForces& f = forces[pairs[group[k]].contact];
    f.torque1 -= move.cross(f.force2);
    f.torque2 += move.cross(f.force2);
}
} // namespace

void MeshContacts::select(std::vector<EnginePair>& pairs, std::vector<EngineContact>& contacts,
                          const EngineBodies& bodies, const std::vector<Facet>& facets,
                          std::vector<ContactForces>& forces, std::vector<int>& live, ContactCounts& counts) {
    // Facet contacts of each particle, grouped by particle and in pair order within a group (the
    // pair index breaks ties: the order of a stable sort by particle, without its buffer).
    std::vector<int>& idx = byParticle_;
    idx.clear();
    for (int i = 0; i < int(pairs.size()); ++i)
        if (pairs[i].real && bodies.kind[pairs[i].b1] == BodyKind::Facet) idx.push_back(i);
    std::sort(idx.begin(), idx.end(), [&](int a, int b) {
        return pairs[a].b2 < pairs[b].b2 || (pairs[a].b2 == pairs[b].b2 && a < b);
    });
    for (std::size_t g = 0; g < idx.size();) {
        std::size_t e = g;
        while (e < idx.size() && pairs[idx[e]].b2 == pairs[idx[g]].b2)
            ++e;
        if (e - g > 1) {
            refs_.clear();
            for (std::size_t k = g; k < e; ++k) {
                const EnginePair& p = pairs[idx[k]];
                const EngineContact& c = contacts[p.contact];
                refs_.push_back({&facets[p.b1], c.feature, c.geom.normal, c.geom.penetrationDepth});
            }
            if (refs_.size() > keepSize_) {
                keepSize_ = std::max(refs_.size(), 2 * keepSize_);
                keep_.reset(new bool[keepSize_]);
            }
            const Real tol = 1e-9 * bodies.maxSemiAxisOf(pairs[idx[g]].b2);
            selectFacetContacts(refs_.data(), int(refs_.size()), keep_.get(), tol);
            if (bodies.kind[pairs[idx[g]].b2] == BodyKind::AngularPolyEllipsoid) {
                group_.assign(idx.begin() + g, idx.begin() + e);
                for (std::size_t k = 0; k < group_.size(); ++k)
                    if (keep_[k])
                        mergeFaceParts(group_, keep_.get(), k, pairs, contacts, facets, forces, tol);
            }
            for (std::size_t k = g; k < e; ++k) {
                if (keep_[k - g]) continue;
                EnginePair& p = pairs[idx[k]];
                --counts.contacts;
                counts.created -= p.created;
                p.real = false;
                p.created = false;
                forces[p.contact] = ContactForces();
                live[idx[k]] = -1;
            }
        }
        g = e;
    }
}

} // namespace pe
