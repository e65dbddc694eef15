#include "engine/EngineSheet.hpp"

#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace pe {

void EngineSheet::attach(std::shared_ptr<ElasticSheet> sheet, Real radius, int material, int firstId,
                         const std::vector<std::array<int, 2>>& clamps, BodyRegistry& registry) {
    if (sheet_) throw std::invalid_argument("sheet: a sheet is attached already");
    if (!sheet) throw std::invalid_argument("sheet: none given");
    const EngineBodies& b = registry.bodies();
    const int nn = sheet->numNodes(), nt = sheet->numTriangles();
    if (firstId < 0 || firstId > std::numeric_limits<int>::max() - nn - nt)
        throw std::invalid_argument("sheet: firstId = " + std::to_string(firstId) +
                                    " leaves no room for its ids in int");
    for (int id : b.yadeId)
        if (id >= firstId)
            throw std::invalid_argument("sheet: firstId = " + std::to_string(firstId) +
                                        " is not above body id " + std::to_string(id));
    std::vector<std::array<int, 3>> cl;
    for (const std::array<int, 2>& c : clamps) {
        if (c[0] < 0 || c[0] >= nn)
            throw std::invalid_argument("sheet: clamped node " + std::to_string(c[0]) + " out of range [0, " +
                                        std::to_string(nn) + ")");
        if (c[1] < 0 || c[1] >= b.size() || b.kind[c[1]] != BodyKind::Wall)
            throw std::invalid_argument("sheet: clamp slot " + std::to_string(c[1]) + " is not a wall");
        cl.push_back({c[0], c[1], b.wallAxis[c[1]]});
    }
    // Checked before anything is added, so a throw leaves the registry as it was.
    const std::vector<FrictMat>& mats = b.materials;
    if (material < 0 || material >= int(mats.size()))
        throw std::invalid_argument("sheet: material " + std::to_string(material) + " out of range");
    if (!(radius >= 0 && radius < std::numeric_limits<Real>::infinity()))
        throw std::invalid_argument("sheet: radius = " + std::to_string(radius) + " must be >= 0");
    const int first = b.size();
    for (int i = 0; i < nn; ++i)
        registry.addNode(firstId + nt + i, sheet->masses()[i]);
    for (int t = 0; t < nt; ++t) {
        const std::array<int, 3>& n = sheet->triangle(t);
        registry.addPFacet(firstId + t, {first + n[0], first + n[1], first + n[2]}, radius, material);
    }
    for (const std::array<int, 3>& c : cl)
        sheet->setFixed(c[0], true);
    sheet_ = std::move(sheet);
    firstSlot_ = first;
    firstId_ = firstId;
    clamps_ = std::move(cl);
    statesIn(registry);
}

void EngineSheet::statesIn(BodyRegistry& registry) const {
    ElasticSheet& s = *sheet_;
    const EngineBodies& b = registry.bodies();
    for (const std::array<int, 3>& c : clamps_) {
        Vector3r v = s.velocities()[c[0]];
        v[c[2]] = b.state[c[1]].vel[c[2]];
        s.setVelocity(c[0], v);
    }
    const std::vector<Vector3r>&x = s.positions(), &v = s.velocities();
    BodyState st;
    for (int i = 0; i < s.numNodes(); ++i) {
        st.pos = x[i];
        st.vel = v[i];
        registry.setState(firstSlot_ + i, st);
    }
}

void EngineSheet::step(const ForceSums& sums, Real dt) const {
    ElasticSheet& s = *sheet_;
    const std::vector<Vector3r>& f = sums.forces();
    for (int i = 0; i < s.numNodes(); ++i) {
        const int slot = firstSlot_ + i;
        if (slot < int(f.size()) && f[slot] != Vector3r::Zero()) s.addNodeForce(i, f[slot]);
    }
    s.step(dt);
}

} // namespace pe
