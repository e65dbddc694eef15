#pragma once
// BroadPhase: the candidate pairs of bodies whose axis-aligned boxes, inflated by a Verlet margin,
// overlap; in open space or in a periodic (possibly sheared) cell. The narrow phase rejects the
// candidates that do not touch.
//
// Algorithm: a uniform grid, hashed in open space, dense and wrapped in a periodic cell, rebuilt
// from scratch when the Verlet margin is used up, and not touched in between.
// Why a grid and not YADE's sweep and prune (InsertionSortCollider): a sweep along one axis costs
// the number of overlaps along that axis, ~N^(2/3) per body in a 3-D packing, unless three sorted
// axes and a pair set are kept up to date incrementally, which costs work on every step even when
// nothing crosses; a grid rebuild is O(N) (counting sorts only, no comparison sort) for any packing
// whose box sizes stay within a bounded ratio of the mean, and periodicity is just index wrapping.
//   - Cell size h = mean largest extent of the inflated boxes; a body enters every grid cell its box
//     touches, and a pair is tested only in the first cell of the overlap of their cell ranges (the
//     cell where, along each axis, one of the two is in its own first cell), so it is found once
//     without a pair set.
//   - In open space the grid is dense over the cells of all but the large bodies (below) when they
//     are no more than the hash would have buckets, 2 entries or 4 N + 64 (a packing; neighbouring
//     cells are then neighbours in memory), hashed otherwise.
//   - In open space, bodies that would enter more than max(64, N/8) grid cells ("large" bodies, e.g.
//     the walls around a packing, a few much bigger than the rest) are tested against every body
//     instead: O(N) each, cheaper than their many grid entries. In a
//     cell the grid is capped at 4 N + 64 cells and a body spans less than half of it.
//   - If all entries together exceed 32 N + 1024 (many bodies far above the mean size), the grid
//     is coarsened by 2 until they do not: memory stays O(N), tests per cell grow instead. A wide
//     size distribution therefore costs more than O(N) per rebuild; a hierarchical grid would not
//     (not needed for the packings this engine targets).
//   - Periodic cell: the grid lives in fractional coordinates (n_k slices along base vector k);
//     a box's cell range is that of its fractional bounding box (exact for orthogonal cells,
//     conservative for sheared ones); the exact test is always on global boxes with body 2
//     shifted by hSize * shift.
//   - Output sorted by (id1, id2) with a counting sort on id1, so the list depends only on inputs.
//
// Verlet logic: at a rebuild each active body's tight box is inflated by verletDist on every side
// and stored. Later updates return the same list while every current tight box still lies inside
// its stored box, which guarantees that every pair of overlapping tight boxes is listed.
// In a periodic cell each body gets, at a rebuild, its period p = floor(hSize^-1 centre) and the
// stored box is the image shifted by -hSize p, near the cell; later the current image
// tight box - hSize_now p is compared, so bodies that follow the cell's homogeneous deformation do
// not trigger rebuilds. A deforming cell also moves images of other bodies by (hSize_now -
// hSize_build) * shift; the comparison widens each box by that bound, and a cell that changed by
// more than a quarter of itself (||hSize_build^-1 (hSize_now - hSize_build)||_inf > 1/4, e.g. a
// YADE cell flip) forces a rebuild, which keeps shifts within {-1, 0, 1}^3 as the bound requires.
//
// Limits (checked at each rebuild, std::invalid_argument naming the values):
//   - periodic: every inflated box must span less than half of the cell across each pair of faces
//     (fractional extent < 1/2, i.e. the cell at least twice as wide as the largest box). Then a box
//     never meets its own image and a pair overlaps through at most one image, so one cellDist per
//     pair is the whole truth. Bodies spanning the cell boundary, or several grid cells, are fine.
//   - boxes must be finite with min <= max; verletDist >= 0 and finite.
// Memory: buffers keep their capacity, so a warmed-up update allocates nothing (bench_broadphase
// counts allocations in its timed loops). Not thread-safe: one BroadPhase per scene, one thread
// calling it. Given a WorkerPool (setPool), the containment test, the search of the grid's buckets and
// the per-body sorts run in chunks on its threads; the list is the same on any number of threads.
#include "bound/Bo1_PolyEllipsoid_Aabb.hpp"
#include "engine/MemoryUse.hpp"
#include "engine/PeriodicCell.hpp"

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pe {

class WorkerPool;

struct CandidatePair {
    int id1, id2;             // body slots (indices into the boxes given to update), id1 < id2
    Eigen::Vector3i cellDist; // body 2 is taken at pos2 + hSize * cellDist (YADE's Interaction::cellDist);
                              // zero in open space
    bool operator==(const CandidatePair& o) const {
        return id1 == o.id1 && id2 == o.id2 && cellDist == o.cellDist;
    }
};

class BroadPhase {
  public:
    struct Params {
        // Margin added to every side of every tight box at a rebuild [length], >= 0. Larger: fewer
        // rebuilds, more candidates. YADE's InsertionSortCollider.verletDist as a length (the
        // engine turns a fraction of the smallest particle size into this length).
        Real verletDist = 0;
    };
    struct Stats {
        long updates = 0;               // calls to update()
        long rebuilds = 0;              // of which rebuilt the candidate list
        std::size_t candidatePairs = 0; // size of the current list
        std::size_t gridEntries = 0;    // (body, grid cell) entries at the last rebuild
        int largeBodies = 0;            // bodies tested against all others at the last rebuild (open space)
        bool denseGrid = false;         // the last rebuild's grid was dense (open space), not hashed
    };

    // Throws std::invalid_argument naming verletDist if it is negative or not finite.
    explicit BroadPhase(const Params& params);
    BroadPhase(); // verletDist = 0

    // nullptr (the default): open space. Otherwise the cell is read at every update (it may deform
    // between steps) and must outlive its use here. Forces a rebuild at the next update.
    void setPeriodic(const PeriodicCell* cell);
    const PeriodicCell* periodic() const { return cell_; }
    // Threads for the next updates: nullptr (the default) runs everything on the calling thread.
    // The pool must outlive its use here; the results do not depend on it.
    void setPool(WorkerPool* pool) { pool_ = pool; }

    // One step. tightBoxes[i]: the current tight box of body slot i, in global coordinates, not
    // wrapped into the cell [length]. active[i] != 0: slot i takes part (2: as a passive body, never
    // paired with another passive one, e.g. two facets of a mesh); an empty vector means all do; otherwise
    // its size must equal tightBoxes.size(). Returns the candidate pairs sorted by (id1, id2), rebuilt if the
    // Verlet margin is used up (or slots, mask or cell mode changed), the previous list otherwise. The
    // reference stays valid until the next update.
    const std::vector<CandidatePair>& update(const std::vector<Aabb>& tightBoxes,
                                             const std::vector<char>& active = {});

    const std::vector<CandidatePair>& pairs() const { return pairs_; }
    // True if the last update rebuilt the list.
    bool rebuiltLastStep() const { return rebuilt_; }
    // Makes the next update rebuild (e.g. after bodies were replaced in the same slots).
    void invalidate() { valid_ = false; }
    const Stats& stats() const { return stats_; }
    const Params& params() const { return params_; }

    // Bytes of the stored boxes, the grid and the candidate list.
    void addMemoryUse(MemoryUse& out) const {
        std::size_t found = found_.capacity() * sizeof(FoundList);
        for (const FoundList& f : found_)
            found += bytesOf(f.pairs);
        out.emplace_back("broad phase: stored boxes",
                         bytesOf(activeAtBuild_) + bytesOf(stored_) + bytesOf(period_) + bytesOf(lo_) +
                             bytesOf(hi_) + bytesOf(fracLo_) + bytesOf(fracHi_) + bytesOf(isLarge_) +
                             bytesOf(activeList_) + bytesOf(largeList_));
        out.emplace_back("broad phase: grid", bytesOf(bucketStart_) + bytesOf(entries_));
        out.emplace_back("broad phase: candidates", found + bytesOf(byId1_) + bytesOf(pairs_));
    }

  private:
    struct Entry {
        int body;           // body slot
        std::uint8_t first; // bit k set: g is the body's first cell along axis k
        Eigen::Vector3i g;  // grid cell, not wrapped
    };
    struct FoundPair {
        int id1, id2;          // id1 < id2
        Eigen::Vector3i shift; // image shift between the stored (near-cell) boxes
    };

    bool needsRebuild(const std::vector<Aabb>& boxes, const std::vector<char>& active) const;
    void rebuild(const std::vector<Aabb>& boxes, const std::vector<char>& active);
    void gridRange(int slot, Eigen::Vector3i& lo, Eigen::Vector3i& hi) const;
    std::uint32_t bucketOf(const Eigen::Vector3i& g) const;
    void findGridPairs();
    void findGridPairs(std::uint32_t firstBucket, std::uint32_t lastBucket,
                       std::vector<FoundPair>& found) const;
    // f(lo, hi, thread) over [0, n) in chunks of `chunk` items on the pool's threads (on this one
    // alone below 4 chunks).
    template <class F> void forChunks(int n, int chunk, F&& f) const;
    int threads() const;
    void findLargeBodyPairs();
    void sortPairs(std::size_t nSlots);

    Params params_;
    const PeriodicCell* cell_ = nullptr;
    WorkerPool* pool_ = nullptr;
    Stats stats_;
    bool rebuilt_ = false;
    bool valid_ = false;

    // State of the last rebuild.
    bool periodicAtBuild_ = false;
    std::size_t slotsAtBuild_ = 0;
    std::vector<char> activeAtBuild_;     // per slot, 0, 1 or 2 (passive)
    std::vector<Aabb> stored_;            // per slot: inflated box, shifted by -hSize p [length]
    std::vector<Eigen::Vector3i> period_; // per slot: p (zero in open space)
    Matrix3r hBuild_ = Matrix3r::Identity(), hBuildInv_ = Matrix3r::Identity();

    // Grid of the last rebuild.
    Eigen::Vector3i nCells_ =
        Eigen::Vector3i::Ones();         // periodic: slices along each base vector; open, dense: cells
    Vector3r origin_ = Vector3r::Zero(); // open space: corner of cell (0, 0, 0) [length]
    Real invCellSize_ = 1;               // open space: 1 / h [1/length]
    bool dense_ = false;                 // open space: nCells_ cells from denseLo_, not hashed
    Eigen::Vector3i denseLo_ = Eigen::Vector3i::Zero();
    int hashShift_ = 0; // open space, hashed: 64 - log2(bucket count)
    std::uint32_t nBuckets_ = 0;

    // Buffers reused from rebuild to rebuild, so that a warmed-up step allocates nothing.
    std::vector<int> activeList_, largeList_;
    std::vector<char> isLarge_;
    std::vector<Eigen::Vector3i> lo_, hi_;  // per slot: grid cell range
    std::vector<Vector3r> fracLo_, fracHi_; // per slot, periodic: padded fractional bounding box
    std::vector<std::uint32_t> bucketStart_;
    std::vector<Entry> entries_; // sorted by bucket
    // One thread's pairs, on cache lines of its own: two lists' ends on one line, written at every
    // pair found, made 2 threads slower than one.
    struct alignas(64) FoundList {
        std::vector<FoundPair> pairs;
    };
    std::vector<FoundList> found_; // per thread
    std::vector<std::uint32_t> byId1_;
    std::vector<CandidatePair> pairs_;
};

} // namespace pe
