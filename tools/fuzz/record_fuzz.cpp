// libFuzzer target for match record files: decodeRecord (a record is a file anyone can hand
// to `kumite replay` or `kumite-desync verify`; version 2 is the match stream in a file,
// version 1 the older network record) must refuse bad bytes with a RecordError and nothing
// else. What it accepts as version 2 must re-encode to the same bytes; a version-1 record
// must read back the same after it is written as version 2.
// The version-2 checksum (the last 8 bytes) is set to match the input before decoding, so the
// fuzzer explores the entries rather than the checksum test. Seed corpus:
// tools/fuzz/record_corpus (regenerate: desync_tests "[.corpus]").

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

#include "game/record_file.h"
#include "kumite/sim/hash.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> bytes(data, data + size);
  if (bytes.size() >= 14 && bytes[4] == 2 && bytes[5] == 0) {
    const std::uint64_t h = kumite::hashBytes(std::span<const std::uint8_t>(bytes).first(bytes.size() - 8));
    for (int i = 0; i < 8; ++i) bytes[bytes.size() - 8 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(h >> (8 * i));
  }
  kumite::Record r;
  try {
    r = kumite::decodeRecord(bytes);
  } catch (const kumite::RecordError&) {
    return 0;
  }
  const std::vector<std::uint8_t> again = kumite::encodeRecord(r);
  if (r.version == kumite::kRecordVersion && again != bytes) std::abort();  // encoding is canonical
  kumite::Record back = kumite::decodeRecord(again);
  back.version = r.version;
  if (!(back == r)) std::abort();
  return 0;
}
