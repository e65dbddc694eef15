#include "engine/BroadPhase.hpp"
#include "engine/WorkerPool.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <atomic>
#include <cassert>
#include <climits>
#include <cmath>
#include <limits>
#include <new>
#include <sstream>
#include <stdexcept>

namespace pe {

namespace {

// A box spans less than this fraction of the periodic cell across each pair of faces.
constexpr Real maxFracExtent = 0.5;
// Grid coordinates in open space are below this (21 bits each in the hash key).
constexpr int maxGridCoord = (1 << 21) - 2;
// Fractional boxes are padded by this much so that rounding in hSize^-1 never drops boxes that
// touch exactly; the exact test on global boxes decides.
constexpr Real fracPad = 1e-10;
// A cell change beyond this (inf-norm of hSize_build^-1 dH) forces a rebuild (see the header).
constexpr Real maxCellChange = 0.25;

inline int wrapIndex(int a, int n) {
    const int r = a % n;
    return r < 0 ? r + n : r;
}
inline bool overlap(const Aabb& a, const Aabb& b, const Vector3r& shiftB) {
    return (a.min.array() <= (b.max + shiftB).array()).all() &&
           ((b.min + shiftB).array() <= a.max.array()).all();
}
inline bool inside(const Vector3r& lo, const Vector3r& hi, const Aabb& s) {
    // Written so that NaN counts as outside.
    return (lo.array() >= s.min.array()).all() && (hi.array() <= s.max.array()).all();
}

} // namespace

BroadPhase::BroadPhase(const Params& params) : params_(params) {
    if (!(params.verletDist >= 0) || !std::isfinite(params.verletDist)) {
        std::ostringstream msg;
        msg << "BroadPhase: verletDist must be finite and >= 0 [length], got " << params.verletDist;
        throw std::invalid_argument(msg.str());
    }
}

BroadPhase::BroadPhase() : BroadPhase(Params()) {}

template <class F> void BroadPhase::forChunks(int n, int chunk, F&& f) const {
    // Fewer than 4 chunks: on the calling thread, as the workers would cost more than they save.
    if (!pool_ || n < 4 * chunk) {
        f(0, n, 0);
        return;
    }
    // A worker must not throw (WorkerPool): an allocation failure is kept and thrown here.
    std::atomic<bool> failed{false};
    pool_->forChunks(n, chunk, [&](int lo, int hi, int t) {
        try {
            f(lo, hi, t);
        } catch (...) {
            failed = true;
        }
    });
    if (failed) throw std::bad_alloc();
}

int BroadPhase::threads() const {
    return pool_ ? pool_->size() : 1;
}

void BroadPhase::setPeriodic(const PeriodicCell* cell) {
    cell_ = cell;
    valid_ = false;
}

const std::vector<CandidatePair>& BroadPhase::update(const std::vector<Aabb>& tightBoxes,
                                                     const std::vector<char>& active) {
    if (!active.empty() && active.size() != tightBoxes.size()) {
        std::ostringstream msg;
        msg << "BroadPhase::update: active has " << active.size() << " entries but tightBoxes has "
            << tightBoxes.size() << " (active must be empty or one entry per body slot)";
        throw std::invalid_argument(msg.str());
    }
    if (tightBoxes.size() > static_cast<std::size_t>(INT_MAX))
        throw std::invalid_argument("BroadPhase: too many bodies");
    ++stats_.updates;
    rebuilt_ = needsRebuild(tightBoxes, active);
    if (rebuilt_) {
        valid_ = false; // stays false if the rebuild throws
        rebuild(tightBoxes, active);
        valid_ = true;
        ++stats_.rebuilds;
    }
    return pairs_;
}

bool BroadPhase::needsRebuild(const std::vector<Aabb>& boxes, const std::vector<char>& active) const {
    if (!valid_ || boxes.size() != slotsAtBuild_ || (cell_ != nullptr) != periodicAtBuild_) return true;
    const int n = int(boxes.size());
    const bool all = active.empty();
    // Set by any chunk that finds a body out of its stored box; the others then stop early.
    std::atomic<bool> out{false};
    if (!cell_) {
        forChunks(n, 512, [&](int lo, int hi, int) {
            for (int i = lo; i < hi && !out.load(std::memory_order_relaxed); ++i) {
                const char a = all ? 1 : std::min<char>(active[i], 2);
                if (a != activeAtBuild_[i] || (a && !inside(boxes[i].min, boxes[i].max, stored_[i])))
                    out = true;
            }
        });
        return out;
    }
    const Matrix3r& h = cell_->hSize;
    const Matrix3r dH = h - hBuild_;
    if (!((hBuildInv_ * dH).cwiseAbs().rowwise().sum().maxCoeff() <= maxCellChange)) return true;
    // Bound on |dH * shift| for shift in {-1, 0, 1}^3: how far the cell's change moved images.
    const Vector3r delta = dH.cwiseAbs().rowwise().sum();
    forChunks(n, 512, [&](int lo, int hi, int) {
        for (int i = lo; i < hi && !out.load(std::memory_order_relaxed); ++i) {
            const char a = all ? 1 : std::min<char>(active[i], 2);
            if (a != activeAtBuild_[i]) out = true;
            if (!a) continue;
            const Vector3r shift = h * period_[i].cast<Real>();
            if (!inside(boxes[i].min - shift - delta, boxes[i].max - shift + delta, stored_[i])) out = true;
        }
    });
    return out;
}

void BroadPhase::rebuild(const std::vector<Aabb>& boxes, const std::vector<char>& active) {
    const int n = static_cast<int>(boxes.size());
    const bool periodic = cell_ != nullptr;
    if (periodic) {
        cell_->check();
        hBuild_ = cell_->hSize;
        hBuildInv_ = hBuild_.inverse();
    } else {
        hBuild_ = hBuildInv_ = Matrix3r::Identity();
    }
    const Matrix3r absInv = hBuildInv_.cwiseAbs();
    periodicAtBuild_ = periodic;
    dense_ = false;
    slotsAtBuild_ = boxes.size();
    activeAtBuild_.assign(n, 0);
    stored_.resize(n);
    period_.assign(n, Eigen::Vector3i::Zero());
    if (periodic) {
        fracLo_.resize(n);
        fracHi_.resize(n);
    }
    activeList_.clear();

    // Store inflated (and, in a cell, shifted) boxes; the mean extent sets the grid cell size.
    const Real v = params_.verletDist;
    Real sumExtent = 0;
    Vector3r lo = Vector3r::Constant(std::numeric_limits<Real>::infinity()), hi = -lo;
    for (int i = 0; i < n; ++i) {
        if (!active.empty() && !active[i]) continue;
        const Aabb& b = boxes[i];
        if (!(b.min.allFinite() && b.max.allFinite() && (b.min.array() <= b.max.array()).all())) {
            std::ostringstream msg;
            msg << "BroadPhase: body " << i << " has an invalid box (min " << b.min.transpose() << ", max "
                << b.max.transpose() << "): it must be finite with min <= max";
            throw std::invalid_argument(msg.str());
        }
        Aabb s{b.min.array() - v, b.max.array() + v};
        if (periodic) {
            const Vector3r f = hBuildInv_ * (0.5 * (b.min + b.max));
            if (!(f.cwiseAbs().maxCoeff() < 1e9)) {
                std::ostringstream msg;
                msg << "BroadPhase: body " << i << " is " << f.transpose()
                    << " cells away from the origin (fractional coordinates): too far for integer cell "
                       "shifts";
                throw std::invalid_argument(msg.str());
            }
            const Eigen::Vector3i p(int(std::floor(f[0])), int(std::floor(f[1])), int(std::floor(f[2])));
            const Vector3r shift = hBuild_ * p.cast<Real>();
            s.min -= shift;
            s.max -= shift;
            const Vector3r uc = hBuildInv_ * (0.5 * (s.min + s.max)), uh = absInv * (0.5 * (s.max - s.min));
            for (int k = 0; k < 3; ++k) {
                if (!(2 * uh[k] < maxFracExtent)) {
                    std::ostringstream msg;
                    msg << "BroadPhase: body " << i << "'s box inflated by verletDist=" << v << " (size "
                        << (s.max - s.min).transpose() << ") spans " << 2 * uh[k]
                        << " of the periodic cell across the faces crossed by base vector " << k
                        << " (cell width " << cell_->widths()[k] << " there); every box must span less than "
                        << maxFracExtent << ": make the cell at least twice as wide as the largest box";
                    throw std::invalid_argument(msg.str());
                }
            }
            fracLo_[i] = uc.array() - uh.array() - fracPad;
            fracHi_[i] = uc.array() + uh.array() + fracPad;
            period_[i] = p;
        }
        stored_[i] = s;
        activeAtBuild_[i] = active.empty() ? 1 : std::min<char>(active[i], 2);
        activeList_.push_back(i);
        sumExtent += (s.max - s.min).maxCoeff();
        lo = lo.cwiseMin(s.min);
        hi = hi.cwiseMax(s.max);
    }
    found_.resize(threads());
    for (FoundList& f : found_)
        f.pairs.clear();
    largeList_.clear();
    stats_.gridEntries = 0;
    const int count = static_cast<int>(activeList_.size());
    if (count >= 2) {
        // Grid geometry, then cell ranges. In open space, bodies that would fill more cells than
        // there are bodies go to the large list. If all entries together exceed a budget (a wide
        // size distribution: many bodies far above the mean), the grid is coarsened by 2 and
        // tried again, trading entries for tests per cell.
        Real h = sumExtent / count; // [length]
        if (!periodic) {
            const Real range = (hi - lo).maxCoeff();
            if (!(h > 0)) h = range > 0 ? range / std::cbrt(Real(count)) : 1;
            h = std::max(h, range / maxGridCoord);
            origin_ = lo;
        }
        lo_.resize(n);
        hi_.resize(n);
        isLarge_.assign(n, 0);
        const std::int64_t largeLimit = std::max<std::int64_t>(64, count / 8);
        const std::int64_t budget = std::int64_t(32) * count + 1024;
        std::int64_t total = 0;
        for (int attempt = 0;; ++attempt, h *= 2) {
            if (periodic) {
                const Vector3r w = cell_->widths();
                const Real maxCells = 4.0 * count + 64;
                Vector3r nf;
                for (int k = 0; k < 3; ++k)
                    nf[k] = std::max<Real>(2, h > 0 ? std::floor(w[k] / h) : maxCells);
                if (nf.prod() > maxCells) {
                    const Real f = std::cbrt(maxCells / nf.prod());
                    for (int k = 0; k < 3; ++k)
                        nf[k] = std::max<Real>(2, std::floor(nf[k] * f));
                }
                nCells_ = nf.cast<int>();
                nBuckets_ = static_cast<std::uint32_t>(nCells_.prod());
            } else {
                invCellSize_ = 1 / h;
                nCells_ = Eigen::Vector3i::Ones();
            }
            largeList_.clear();
            total = 0;
            for (int i : activeList_) {
                gridRange(i, lo_[i], hi_[i]);
                const Eigen::Vector3i span = hi_[i] - lo_[i] + Eigen::Vector3i::Ones();
                const std::int64_t cells = std::int64_t(span[0]) * span[1] * span[2];
                isLarge_[i] = !periodic && cells > largeLimit;
                if (isLarge_[i])
                    largeList_.push_back(i);
                else
                    total += cells;
            }
            const bool coarsest = periodic ? (nCells_.array() == 2).all() : h * 2 > (hi - lo).maxCoeff();
            if (total <= budget || coarsest || attempt == 10) break;
        }
        if (!periodic) {
            // Bodies that fill their bounding box (a packing) get a dense grid over it, if it has
            // no more cells than the hash would have buckets (2 entries, or 4 N + 64): cells next to
            // each other are next to each other in memory, so a rebuild after other work evicted
            // the grid from the cache misses far less than with hashed buckets (measured in the
            // engine at N = 4000: the counting sort took 1-5 ms with hashing). A sparse cloud, or
            // one far-out body, gets the hash. (Large bodies are not in the grid and do not count.)
            Eigen::Vector3i gLo = Eigen::Vector3i::Constant(maxGridCoord), gHi = Eigen::Vector3i::Zero();
            for (int i : activeList_)
                if (!isLarge_[i]) {
                    gLo = gLo.cwiseMin(lo_[i]);
                    gHi = gHi.cwiseMax(hi_[i]);
                }
            const Eigen::Vector3i dims = (gHi - gLo).cwiseMax(0) + Eigen::Vector3i::Ones();
            const std::int64_t cells = std::int64_t(dims[0]) * dims[1] * dims[2];
            dense_ = cells <= std::max(4 * std::int64_t(count) + 64, 2 * total);
            if (dense_) {
                denseLo_ = gLo;
                nCells_ = dims;
                nBuckets_ = std::uint32_t(cells);
            } else {
                int bits = 4;
                while ((std::int64_t(1) << bits) < 2 * total)
                    ++bits;
                hashShift_ = 64 - bits;
                nBuckets_ = std::uint32_t(1) << bits;
            }
        }

        // Counting sort of (body, cell) entries by bucket: count, prefix sum, place.
        bucketStart_.assign(std::size_t(nBuckets_) + 1, 0);
        const auto forEachCell = [&](int i, auto&& f) {
            Eigen::Vector3i g;
            for (g[2] = lo_[i][2]; g[2] <= hi_[i][2]; ++g[2])
                for (g[1] = lo_[i][1]; g[1] <= hi_[i][1]; ++g[1])
                    for (g[0] = lo_[i][0]; g[0] <= hi_[i][0]; ++g[0])
                        f(g);
        };
        for (int i : activeList_)
            if (!isLarge_[i]) forEachCell(i, [&](const Eigen::Vector3i& g) { ++bucketStart_[bucketOf(g)]; });
        std::uint32_t sum = 0;
        for (std::uint32_t b = 0; b < nBuckets_; ++b) {
            const std::uint32_t c = bucketStart_[b];
            bucketStart_[b] = sum;
            sum += c;
        }
        entries_.resize(total);
        // After placing, bucketStart_[b] is the end of bucket b.
        for (int i : activeList_)
            if (!isLarge_[i])
                forEachCell(i, [&](const Eigen::Vector3i& g) {
                    const std::uint8_t first =
                        (g[0] == lo_[i][0]) | (g[1] == lo_[i][1]) << 1 | (g[2] == lo_[i][2]) << 2;
                    entries_[bucketStart_[bucketOf(g)]++] = {i, first, g};
                });
        stats_.gridEntries = std::size_t(total);

        findGridPairs();
        findLargeBodyPairs();
    }
    stats_.largeBodies = static_cast<int>(largeList_.size());
    stats_.denseGrid = dense_;
    sortPairs(n);
}

void BroadPhase::gridRange(int i, Eigen::Vector3i& lo, Eigen::Vector3i& hi) const {
    if (periodicAtBuild_) {
        for (int k = 0; k < 3; ++k) {
            lo[k] = int(std::floor(fracLo_[i][k] * nCells_[k]));
            hi[k] = int(std::floor(fracHi_[i][k] * nCells_[k]));
        }
    } else {
        for (int k = 0; k < 3; ++k) {
            lo[k] = int(std::floor((stored_[i].min[k] - origin_[k]) * invCellSize_));
            hi[k] = std::min(maxGridCoord, int(std::floor((stored_[i].max[k] - origin_[k]) * invCellSize_)));
        }
    }
}

std::uint32_t BroadPhase::bucketOf(const Eigen::Vector3i& g) const {
    if (periodicAtBuild_)
        return std::uint32_t(wrapIndex(g[0], nCells_[0]) +
                             nCells_[0] *
                                 (wrapIndex(g[1], nCells_[1]) + nCells_[1] * wrapIndex(g[2], nCells_[2])));
    if (dense_) {
        const Eigen::Vector3i d = g - denseLo_;
        return std::uint32_t(d[0] + nCells_[0] * (d[1] + nCells_[1] * d[2]));
    }
    // Fibonacci hashing of the packed coordinates (each in [0, 2^21)).
    const std::uint64_t key = std::uint64_t(g[0]) | std::uint64_t(g[1]) << 21 | std::uint64_t(g[2]) << 42;
    return std::uint32_t((key * 0x9E3779B97F4A7C15ull) >> hashShift_);
}

void BroadPhase::findGridPairs() {
    // Buckets in chunks on the threads, each into its own list (sortPairs orders them all).
    forChunks(int(nBuckets_), 64, [&](int lo, int hi, int t) { findGridPairs(lo, hi, found_[t].pairs); });
}

void BroadPhase::findGridPairs(std::uint32_t first, std::uint32_t last, std::vector<FoundPair>& found) const {
    const bool periodic = periodicAtBuild_;
    std::uint32_t begin = first == 0 ? 0 : bucketStart_[first - 1];
    for (std::uint32_t b = first; b < last; begin = bucketStart_[b], ++b) {
        const std::uint32_t end = bucketStart_[b];
        for (std::uint32_t a = begin; a < end; ++a) {
            const Entry& A = entries_[a];
            for (std::uint32_t c = a + 1; c < end; ++c) {
                const Entry& B = entries_[c];
                // The overlap of both cell ranges starts, along each axis, where the later-starting
                // body starts: test the pair only there. (In a cell both entries are the same wrapped
                // cell, so B's image is shifted by A.g - B.g cells, and the same rule holds.)
                if ((A.first | B.first) != 7 || A.body == B.body) continue;
                if (activeAtBuild_[A.body] == 2 && activeAtBuild_[B.body] == 2) continue; // both passive
                Eigen::Vector3i shift = Eigen::Vector3i::Zero();
                Vector3r d = Vector3r::Zero();
                if (periodic) {
                    for (int k = 0; k < 3; ++k)
                        shift[k] = (A.g[k] - B.g[k]) / nCells_[k];
                    d = hBuild_ * shift.cast<Real>();
                } else if (A.g != B.g) {
                    continue; // different cells, same hash bucket
                }
                if (!overlap(stored_[A.body], stored_[B.body], d)) continue;
                // Entries of a bucket are in body order, so A.body < B.body.
                assert(A.body < B.body);
                found.push_back({A.body, B.body, shift});
            }
        }
    }
}

void BroadPhase::findLargeBodyPairs() {
    std::vector<FoundPair>& found = found_[0].pairs;
    for (int L : largeList_) {
        for (int j : activeList_) {
            if (j == L || (isLarge_[j] && j < L)) continue; // a pair of large bodies is tested once
            if (activeAtBuild_[L] == 2 && activeAtBuild_[j] == 2) continue;
            if (!overlap(stored_[L], stored_[j], Vector3r::Zero())) continue;
            if (L < j)
                found.push_back({L, j, Eigen::Vector3i::Zero()});
            else
                found.push_back({j, L, Eigen::Vector3i::Zero()});
        }
    }
}

void BroadPhase::sortPairs(std::size_t nSlots) {
    // Counting sort on id1, then each id1 group by id2 (groups are small but for large bodies). A
    // pair is found once (see the header), so the result does not depend on the order of the lists,
    // i.e. on which thread found what; the shift breaks ties all the same.
    byId1_.assign(nSlots + 1, 0);
    std::size_t total = 0;
    for (const FoundList& found : found_) {
        total += found.pairs.size();
        for (const FoundPair& p : found.pairs)
            ++byId1_[p.id1 + 1];
    }
    for (std::size_t i = 1; i <= nSlots; ++i)
        byId1_[i] += byId1_[i - 1];
    pairs_.resize(total);
    for (const FoundList& found : found_)
        for (const FoundPair& p : found.pairs)
            pairs_[byId1_[p.id1]++] = {p.id1, p.id2, period_[p.id1] - period_[p.id2] + p.shift};
    // byId1_[i] is now the end of group i.
    const auto before = [](const CandidatePair& a, const CandidatePair& b) {
        if (a.id2 != b.id2) return a.id2 < b.id2;
        return std::lexicographical_compare(a.cellDist.data(), a.cellDist.data() + 3, b.cellDist.data(),
                                            b.cellDist.data() + 3);
    };
    forChunks(int(nSlots), 256, [&](int lo, int hi, int) {
        for (int i = lo; i < hi; ++i) {
            const auto first = pairs_.begin() + (i == 0 ? 0 : byId1_[i - 1]),
                       last = pairs_.begin() + byId1_[i];
            if (last - first <= 16) {
                for (auto it = first + (first != last); it < last; ++it)
                    for (auto jt = it; jt > first && before(*jt, *(jt - 1)); --jt)
                        std::iter_swap(jt, jt - 1);
            } else {
                std::sort(first, last, before);
            }
        }
    });
    stats_.candidatePairs = pairs_.size();
}

} // namespace pe
