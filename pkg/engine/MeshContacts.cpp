#include "engine/MeshContacts.hpp"

#include <algorithm>

namespace pe {

void MeshContacts::select(std::vector<EnginePair>& pairs, const std::vector<EngineContact>& contacts,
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
            const Real tol = 1e-9 * bodies.shapes[bodies.shape[pairs[idx[g]].b2]].shape.maxSemiAxis();
            selectFacetContacts(refs_.data(), int(refs_.size()), keep_.get(), tol);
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
