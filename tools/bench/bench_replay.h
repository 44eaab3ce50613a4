#pragma once
// `kumite-bench seek`: how long a replay takes to seek anywhere in a 100-point match.

#include <string>
#include <vector>

namespace kumite::bench {

/// Times seeks to random frames of a record (by default a 100-point scripted match made on
/// the spot), with the record's keyframes and without them (from the first frame).
int runSeekBench(const std::vector<std::string>& args);

}  // namespace kumite::bench
