#include "engine/EngineParams.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pe {

const char* contactLawName(ContactLaw law) {
    return law == ContactLaw::Mindlin ? "Mindlin" : "CundallStrack";
}

void checkThreads(int threads) {
    if (threads < 0) throw std::invalid_argument("threads = " + std::to_string(threads) + " must be >= 0");
}

void checkEngineParams(const EngineParams& p) {
    checkThreads(p.threads);
    if (!(std::isfinite(p.verletFraction) && p.verletFraction >= 0))
        throw std::invalid_argument("verletFraction = " + std::to_string(p.verletFraction) + " must be >= 0");
    if (!(p.normalDampingRatio >= 0 && p.shearDampingRatio >= 0))
        throw std::invalid_argument("damping ratios must be >= 0");
    if (p.law != ContactLaw::CundallStrack && p.law != ContactLaw::Mindlin)
        throw std::invalid_argument("law = " + std::to_string(int(p.law)) + " is not a contact law");
    auto nonNegative = [](const char* what, Real v) {
        if (!(std::isfinite(v) && v >= 0))
            throw std::invalid_argument(std::string(what) + " = " + std::to_string(v) +
                                        " must be finite and >= 0");
    };
    nonNegative("betan", p.betan);
    nonNegative("betas", p.betas);
    nonNegative("krot", p.krot);
    nonNegative("ktwist", p.ktwist);
    nonNegative("rollingFriction", p.rollingFriction);
    // Each law has its own damping form; a ratio meant for the other would be silently ignored.
    if (p.law == ContactLaw::Mindlin && (p.normalDampingRatio > 0 || p.shearDampingRatio > 0))
        throw std::invalid_argument("normalDamping/shearDamping are the CundallStrack law's damping; the "
                                    "Mindlin law takes betan, betas "
                                    "(YADE's Ip2_FrictMat_FrictMat_MindlinPhys)");
    if (p.law == ContactLaw::CundallStrack && (p.betan > 0 || p.betas > 0))
        throw std::invalid_argument("betan = " + std::to_string(p.betan) +
                                    ", betas = " + std::to_string(p.betas) +
                                    " are the Mindlin law's damping; with CundallStrack use "
                                    "normalDamping/shearDamping");
    if (p.rollingFriction > 0 && !(p.krot > 0))
        throw std::invalid_argument("rollingFriction = " + std::to_string(p.rollingFriction) +
                                    " limits a rolling moment that only a rolling stiffness krot > 0 "
                                    "builds up (krot = " +
                                    std::to_string(p.krot) + ")");
}

} // namespace pe
