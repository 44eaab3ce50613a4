#pragma once
// The version every Kumite program reports with --version (and match records carry): the
// CMake project version, and the git commit when it was built from a checkout.

#include <string>
#include <string_view>
#include <vector>

namespace kumite {

/// The release version, "MAJOR.MINOR.PATCH" (the CMake project version).
std::string_view version();

/// The commit the build came from: 12 hex digits, "-dirty" appended when the checkout had
/// uncommitted changes; empty when not built from a git checkout.
std::string_view gitCommit();

/// "<program> <version>", plus " (git <commit>)" when the commit is known: what --version prints.
std::string versionLine(std::string_view program);

/// True when `args` (the command line without the program name) holds --version before any "--".
bool wantsVersion(const std::vector<std::string>& args);

}  // namespace kumite
