// The program's name and version, as written into every output's `generator` and printed by `--version`.
// Its own header so that the CLI's entry point and the writers need not include the cook stage for it.
#pragma once

#include <string>

namespace proxycook {

// "proxycook X.Y.Z" (X.Y.Z from CMake's project(VERSION ...)).
std::string generatorName();

}  // namespace proxycook
