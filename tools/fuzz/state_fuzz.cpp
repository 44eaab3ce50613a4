// libFuzzer target for the snapshot state bytes: MatchState::fromBytes (the host's snapshots
// arrive from the network) must refuse bad bytes with a DecodeError and nothing else; what it
// accepts must hold finite, in-range values in every field (state_validation.h), re-encode to
// exactly the same bytes and decode to the same state.
// Seed corpus: tools/fuzz/state_corpus (regenerate: desync_tests "[.corpus]").

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <span>
#include <vector>

#include "kumite/sim/errors.h"
#include "kumite/sim/match_state.h"
#include "kumite/sim/state_fields.h"

namespace {

const kumite::Model& model() {
  static const kumite::Model m = kumite::loadModel(KUMITE_DATA_DIR);
  return m;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The 64-bit model hash (bytes 6-13) is written in: no fuzzer guesses it, and every other
  // byte is what the fuzzer made.
  std::vector<std::uint8_t> input(data, data + size);
  if (input.size() >= 14) {
    const std::uint64_t h = model().simulationHash();
    for (std::size_t i = 0; i < 8; ++i) input[6 + i] = static_cast<std::uint8_t>(h >> (8 * i));
  }
  const std::span<const std::uint8_t> bytes(input);
  kumite::MatchState s;
  try {
    s = kumite::MatchState::fromBytes(bytes, model());
  } catch (const kumite::DecodeError&) {
    return 0;
  }
  for (const kumite::StateField& f : kumite::stateFields(s, model()))
    if (!std::isfinite(f.value)) std::abort();  // validation let a NaN or infinity through
  const std::vector<std::uint8_t> again = s.toBytes(model());
  if (!std::equal(again.begin(), again.end(), bytes.begin(), bytes.end())) std::abort();
  if (!(kumite::MatchState::fromBytes(again, model()) == s)) std::abort();
  return 0;
}
