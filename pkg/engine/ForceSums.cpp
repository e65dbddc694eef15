#include "engine/ForceSums.hpp"

#include "engine/EngineThreads.hpp"

#include <utility>

namespace pe {

void ForceSums::buildIncidence(const std::vector<EnginePair>& pairs, const EngineBodies& bodies,
                               WorkerPool* pool) {
    // Per body, its pairs in pair order (a counting sort): entry 2 i + side, side 0 for body 1 (which
    // takes -force2 and torque1), 1 for body 2. A PFacet's side is left out (its nodes take it).
    // The pairs come in B contiguous blocks, counted and placed on the engine's threads: block b's
    // entries go after those of blocks 0 .. b-1 in every body's list, so each list is in pair order
    // for any B (the same incidence on any thread count).
    const int n = bodies.size();
    const int m = int(pairs.size());
    const int B = pool && m >= 4096 ? pool->size() : 1;
    // blockAt_[b * n + s]: first the count of block b's entries of body s, then where the next goes.
    blockAt_.assign(std::size_t(B) * n, 0);
    const auto blocks = [&](auto&& perPair) {
        auto run = [&](int lo, int hi, int) {
            for (int b = lo; b < hi; ++b) {
                int* at = blockAt_.data() + std::size_t(b) * n;
                const std::pair<int, int> r = WorkerPool::block(m, b, B);
                for (int i = r.first; i < r.second; ++i)
                    perPair(at, i, pairs[i]);
            }
        };
        forChunks(pool, B, 2, run); // (B is the pool's size: each thread starts on a block of its own)
    };
    blocks([&](int* at, int, const EnginePair& c) {
        if (!bodies.isPFacet(c.b1)) ++at[c.b1];
        ++at[c.b2];
    });
    incStart_.resize(n + 1);
    int next = 0;
    for (int s = 0; s < n; ++s) {
        incStart_[s] = next;
        for (int b = 0; b < B; ++b) {
            int& at = blockAt_[std::size_t(b) * n + s];
            const int count = at;
            at = next;
            next += count;
        }
    }
    incStart_[n] = next;
    incEntry_.resize(next);
    blocks([&](int* at, int i, const EnginePair& c) {
        if (!bodies.isPFacet(c.b1)) incEntry_[at[c.b1]++] = 2 * i;
        incEntry_[at[c.b2]++] = 2 * i + 1;
    });
    valid_ = true;
}

void ForceSums::sum(const std::vector<EnginePair>& pairs, const std::vector<ContactForces>& forces,
                    const std::vector<int>& live, const EngineBodies& bodies, WorkerPool* pool) {
    // A pair that is not a contact (about half the candidates) is skipped without reading its
    // forces: they are zeros, which would change no sum (a sum that starts at +0 never becomes -0),
    // so skipping them gives the same bits.
    if (!valid_) buildIncidence(pairs, bodies, pool);
    const int n = bodies.size();
    force_.resize(n);
    torque_.resize(n);
    hit_.resize(n);
    forChunks(pool, n, 256, [&](int lo, int hi, int) {
        for (int s = lo; s < hi; ++s) {
            Vector3r f = Vector3r::Zero(), t = Vector3r::Zero();
            char any = 0;
            for (int k = incStart_[s]; k < incStart_[s + 1]; ++k) {
                const int e = incEntry_[k];
                const int r = live[e >> 1];
                if (r < 0) continue;
                const ContactForces& c = forces[r];
                any = 1;
                if (e & 1) {
                    f += c.force2;
                    t += c.torque2;
                } else {
                    f -= c.force2;
                    t += c.torque1;
                }
            }
            force_[s] = f;
            torque_[s] = t;
            hit_[s] = any;
        }
    });
}

void ForceSums::listLoaded(const std::vector<char>* writes) {
    loaded_.clear();
    for (int s = 0; s < int(hit_.size()); ++s)
        if (hit_[s] && (!writes || (*writes)[s])) loaded_.push_back(s);
}

} // namespace pe
