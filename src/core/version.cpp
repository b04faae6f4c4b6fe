#include "motioncue/version.hpp"

#ifndef MOTIONCUE_BUILD_VERSION
#error "MOTIONCUE_BUILD_VERSION is set by src/CMakeLists.txt"
#endif
#ifndef MOTIONCUE_GIT_REVISION
#define MOTIONCUE_GIT_REVISION "unknown"
#endif

namespace motioncue {

const char* version() noexcept { return MOTIONCUE_BUILD_VERSION; }
const char* git_revision() noexcept { return MOTIONCUE_GIT_REVISION; }

}  // namespace motioncue
