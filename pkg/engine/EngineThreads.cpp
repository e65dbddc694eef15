#include "engine/EngineThreads.hpp"

#include <omp.h>

namespace pe {

WorkerPool* EngineThreads::forStep(int requested) {
    const int threads = requested > 0 ? requested : omp_get_max_threads();
    // A pool made before a fork has no workers in the child, and cannot even be destroyed there:
    // let it go (a few bytes) and make a new one.
    if (pool_ && !pool_->inThisProcess()) (void)pool_.release();
    if (threads == 1)
        pool_.reset();
    else if (!pool_ || pool_->size() != threads)
        pool_ = std::make_unique<WorkerPool>(threads);
    return pool_.get();
}

} // namespace pe
