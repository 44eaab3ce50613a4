// libFuzzer target for the match stream codec: decodeStreamEntry() must refuse bad bytes with
// a DecodeError and nothing else (no crash, no other exception, no sanitizer report), and
// whatever it accepts must re-encode to exactly the same bytes and decode to the same entry.
//
//   bash tools/fuzz/run_stream_fuzz.sh SOURCE_DIR BUILD_DIR RUNS
// The seed corpus (tools/fuzz/stream_corpus) holds one valid entry per kind (regenerate:
// stream_tests "[.corpus]").

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "game/match_stream.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  kumite::StreamEntry entry;
  try {
    entry = kumite::decodeStreamEntry(bytes);
  } catch (const kumite::DecodeError&) {
    return 0;  // refusing is the right answer for most inputs
  }
  const std::vector<std::uint8_t> again = kumite::encodeStreamEntry(entry);
  if (!std::equal(again.begin(), again.end(), bytes.begin(), bytes.end())) std::abort();  // encoding is canonical
  if (!(kumite::decodeStreamEntry(again) == entry)) std::abort();
  return 0;
}
