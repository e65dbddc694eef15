// ElasticSheet's checkpoint text (ElasticSheet::stateToText, fromText).
#include "engine/ElasticSheet.hpp"
#include "engine/StateText.hpp"

#include <sstream>
#include <utility>

namespace pe {

namespace {
const char* const MAGIC = "polyellipsoid-sheet-state";
const int VERSION = 1;
using statetext::put;
} // namespace

std::string ElasticSheet::stateToText() const {
    std::ostringstream o;
    o << MAGIC << " " << VERSION << "\n";
    o << "nodes " << numNodes() << " triangles " << numTriangles() << "\n";
    o << "material";
    for (Real x : {et_, nu_, p_, damping_})
        put(o, x);
    o << "\n";
    for (const Element& e : elements_)
        o << e.n[0] << " " << e.n[1] << " " << e.n[2] << "\n";
    for (int i = 0; i < numNodes(); ++i) {
        o << int(fixed_[i]);
        put(o, m_[i]);
        for (const Vector3r* v : {&X_[i], &x_[i], &v_[i], &f_[i]})
            put(o, *v);
        o << "\n";
    }
    o << "end\n";
    return o.str();
}

std::shared_ptr<ElasticSheet> ElasticSheet::fromText(const std::string& text) {
    statetext::Reader r(text, "sheet state");
    if (r.word() != MAGIC) r.fail("not a sheet state (no '" + std::string(MAGIC) + "' header)");
    const long version = r.integer();
    if (version != VERSION)
        r.fail("version " + std::to_string(version) + ", this engine reads " + std::to_string(VERSION));
    r.expect("nodes");
    const long n = r.integer();
    r.expect("triangles");
    const long nt = r.integer();
    // (the constructor refuses fewer than 3 nodes or no triangle; this only bounds the reads)
    if (n < 0 || nt < 0 || n > (1L << 24) || nt > (1L << 25)) r.fail("node or triangle count out of range");
    r.expect("material");
    const Real et = r.real(), nu = r.real(), pressure = r.real(), damping = r.real();
    std::vector<std::array<int, 3>> tris(nt);
    for (long t = 0; t < nt; ++t) {
        r.line = int(t + 1);
        for (int k = 0; k < 3; ++k)
            tris[t][k] = int(r.integer());
    }
    std::vector<Vector3r> X(n), x(n), v(n), f(n);
    std::vector<Real> m(n);
    std::vector<char> fixed(n);
    for (long i = 0; i < n; ++i) {
        r.line = int(nt + i + 1);
        const long c = r.integer();
        if (c != 0 && c != 1) r.fail("clamp flag " + std::to_string(c) + " is neither 0 nor 1");
        fixed[i] = char(c);
        m[i] = r.real();
        X[i] = r.vec();
        x[i] = r.vec();
        v[i] = r.vec();
        f[i] = r.vec();
        if (!(x[i].allFinite() && v[i].allFinite() && f[i].allFinite()))
            r.fail("node " + std::to_string(i) + " has a state that is not finite");
    }
    r.expect("end");
    // The reference shape is the constructor's, from the same positions: the same bits as the
    // saved sheet's elements (resetReference computes them alike).
    auto s = std::make_shared<ElasticSheet>(std::move(X), std::move(tris), std::move(m), et, nu);
    s->setPressure(pressure);
    s->setDamping(damping);
    s->x_ = std::move(x);
    s->v_ = std::move(v);
    s->f_ = std::move(f);
    s->fixed_ = std::move(fixed);
    return s;
}

} // namespace pe
