#include "common/version.h"

#ifndef PROXYCOOK_VERSION
#define PROXYCOOK_VERSION "0.0.0"  // a build outside CMake
#endif

namespace proxycook {

std::string generatorName() { return std::string("proxycook ") + PROXYCOOK_VERSION; }

}  // namespace proxycook
