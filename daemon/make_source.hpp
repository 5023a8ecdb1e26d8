#pragma once
// The [source] table turned into a running Source.

#include <memory>

#include "capture/source.hpp"
#include "config/config.hpp"
#include "daemon/spool.hpp"

namespace shadescan {

// Throws Error(config) for a source that cannot work as configured (missing replay path, a camera
// kind this build lacks), Error(io) for folders that cannot be created.
std::unique_ptr<Source> make_source(const Config& config, const Spool& spool);

}  // namespace shadescan
