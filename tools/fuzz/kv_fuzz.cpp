// libFuzzer target for the data files' parser (character.kv, params.kv): KvFile::parse and
// every typed lookup on what it parsed must refuse bad text with a DataError and nothing else
// (no crash, no other exception, no sanitizer report), and a number it returns is finite.
// Seed corpus: tools/fuzz/kv_corpus (copies of data/*.kv).

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "kumite/sim/errors.h"
#include "sim/kv_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using kumite::detail::KvFile;
  const std::string text(reinterpret_cast<const char*>(data), size);
  KvFile f;
  try {
    f = KvFile::parse(text, "fuzz.kv");
  } catch (const kumite::DataError&) {
    return 0;
  }
  auto attempt = [](auto&& lookup) {
    try {
      lookup();
    } catch (const kumite::DataError&) {
    }
  };
  // Each refused lookup throws, and under the sanitizers a throw costs tens of µs: the typed
  // lookups are tried on the first 32 entries, which keeps an input near a millisecond.
  int budget = 32;
  for (const auto& s : f.sections()) {
    attempt([&] { (void)f.section(s.type, s.name); });
    for (const auto& e : s.entries) {
      if (budget-- <= 0) break;
      attempt([&] {
        if (!std::isfinite(f.number(s, e.key))) std::abort();
      });
      attempt([&] { (void)f.integer(s, e.key); });
      attempt([&] {
        for (double v : f.numbers(s, e.key, 3))
          if (!std::isfinite(v)) std::abort();
      });
      attempt([&] { (void)f.vec3(s, e.key); });
      attempt([&] { (void)f.word(s, e.key); });
    }
  }
  attempt([&] { f.rejectUnused(); });
  return 0;
}
