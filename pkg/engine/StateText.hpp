#pragma once
// The text form of checkpointed state (the engine's contacts, an ElasticSheet): every double in
// hexadecimal floating point, so a resumed run starts from the very bits the interrupted one had;
// a reader that names the record where a corrupt text goes wrong.
#include "base/Types.hpp"

#include <cstdio>
#include <cstdlib>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace pe::statetext {

inline void put(std::ostream& o, Real x) {
    char buf[40];
    std::snprintf(buf, sizeof buf, " %a", x);
    o << buf;
}
inline void put(std::ostream& o, const Vector3r& v) {
    for (int i = 0; i < 3; ++i)
        put(o, v[i]);
}

struct Reader {
    std::istringstream in;
    std::string what; // "engine state", "sheet state": the messages' subject
    int line = 0;
    Reader(const std::string& s, std::string subject) : in(s), what(std::move(subject)) {}
    [[noreturn]] void fail(const std::string& why) const {
        throw std::invalid_argument(what + " is corrupt: " + why + " (record " + std::to_string(line) + ")");
    }
    std::string word() {
        std::string w;
        if (!(in >> w)) fail("unexpected end");
        return w;
    }
    long integer() {
        const std::string w = word();
        char* end = nullptr;
        const long v = std::strtol(w.c_str(), &end, 10);
        if (end == w.c_str() || *end) fail("'" + w + "' is not an integer");
        return v;
    }
    Real real() {
        const std::string w = word();
        char* end = nullptr;
        const Real v = std::strtod(w.c_str(), &end);
        if (end == w.c_str() || *end) fail("'" + w + "' is not a number");
        return v;
    }
    Vector3r vec() {
        Vector3r v;
        for (int i = 0; i < 3; ++i)
            v[i] = real();
        return v;
    }
    void expect(const std::string& w) {
        const std::string got = word();
        if (got != w) fail("expected '" + w + "', found '" + got + "'");
    }
};

} // namespace pe::statetext
