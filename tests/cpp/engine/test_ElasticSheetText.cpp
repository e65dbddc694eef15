#include "engine/ElasticSheet.hpp"
#include "engine/SheetMeshes.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

using namespace pe;

namespace {

// A cylinder sheet part-way through a pressurised, damped run, its end rings clamped and moving.
std::shared_ptr<ElasticSheet> runningSheet() {
    const SheetMesh m = cylinderSheet(0.0075, 0.03, 20);
    auto s = std::make_shared<ElasticSheet>(m.nodes, m.triangles, std::vector<Real>(m.nodes.size(), 1e-5),
                                            100., 1. / 3);
    s->setDamping(0.3);
    s->setPressure(-2e3);
    for (int i : m.ring(0))
        s->setFixed(i, true);
    for (int i : m.ring(m.nRings - 1)) {
        s->setFixed(i, true);
        s->setVelocity(i, Vector3r(0, 0, -0.01));
    }
    for (int k = 0; k < 200; ++k)
        s->step(1e-6);
    s->resetReference();
    for (int k = 0; k < 50; ++k)
        s->step(1e-6);
    return s;
}

} // namespace

TEST(ElasticSheetText, ARestoredSheetGoesOnOnTheSameBits) {
    auto a = runningSheet();
    const std::string text = a->stateToText();
    auto b = ElasticSheet::fromText(text);
    EXPECT_EQ(b->stateToText(), text);
    EXPECT_EQ(b->forces(), a->forces()); // the last step's read-out too
    for (int k = 0; k < 300; ++k) {
        a->step(1e-6);
        b->step(1e-6);
    }
    EXPECT_EQ(a->positions(), b->positions());
    EXPECT_EQ(a->velocities(), b->velocities());
    EXPECT_EQ(a->elasticEnergy(), b->elasticEnergy());
    for (int i = 0; i < a->numNodes(); ++i)
        EXPECT_EQ(a->isFixed(i), b->isFixed(i));
}

TEST(ElasticSheetText, ACorruptTextIsRefusedNamingWhatIsWrong) {
    const std::string text = runningSheet()->stateToText();
    const auto refuses = [](const std::string& t, const std::string& what) {
        try {
            ElasticSheet::fromText(t);
            ADD_FAILURE() << "accepted; expected a refusal naming '" << what << "'";
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
        }
    };
    refuses("", "unexpected end");
    refuses("something else", "not a sheet state");
    refuses(text.substr(0, text.size() / 2), "sheet state is corrupt");
    std::string noEnd = text;
    noEnd.replace(noEnd.rfind("end"), 3, "xyz");
    refuses(noEnd, "expected 'end'");
    std::string badFlag = text;
    // the first node record starts with its clamp flag: make it 7
    const std::size_t firstNode = badFlag.find('\n', badFlag.find("material")) + 1;
    std::size_t at = firstNode;
    for (int t = 0; t < runningSheet()->numTriangles(); ++t)
        at = badFlag.find('\n', at) + 1;
    badFlag[at] = '7';
    refuses(badFlag, "clamp flag 7");
    std::string nan = text;
    const std::size_t p = nan.find(" 0x", at);
    nan.replace(p + 1, nan.find(' ', p + 1) - p - 1, "nan");
    refuses(nan, "mass of node 0");
}
