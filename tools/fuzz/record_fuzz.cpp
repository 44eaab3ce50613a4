// libFuzzer target for match records: MatchRecord::fromBytes (a record is a file anyone can
// hand to `kumite-desync verify` or a replay) must refuse bad bytes with a DecodeError and
// nothing else; what it accepts must re-encode to the same bytes and decode to the same record.
// Seed corpus: tools/fuzz/record_corpus (regenerate: desync_tests "[.corpus]").

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "game/match_record.h"
#include "kumite/sim/errors.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  kumite::MatchRecord r;
  try {
    r = kumite::MatchRecord::fromBytes(bytes);
  } catch (const kumite::DecodeError&) {
    return 0;
  }
  const std::vector<std::uint8_t> again = r.toBytes();
  if (!std::equal(again.begin(), again.end(), bytes.begin(), bytes.end())) std::abort();
  if (!(kumite::MatchRecord::fromBytes(again) == r)) std::abort();
  return 0;
}
