// The text form of a MatchState: written and parsed through the one field table.

#include "kumite/sim/state_text.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "kumite/sim/errors.h"
#include "kumite/sim/hash.h"
#include "kumite/sim/state_fields.h"
#include "kumite/sim/state_validation.h"

namespace kumite {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

}  // namespace

std::string stateText(const MatchState& s, const Model& model) {
  std::ostringstream o;
  o << "# kumite match state, frame " << s.frame << ", hash " << hashHex(s.hash(model)) << "\n"
    << "# one field per line: key = value   # unit; kumite-desync diff compares two of these\n";
  for (const StateField& f : stateFields(s, model)) {
    char value[64];
    if (f.integer)
      std::snprintf(value, sizeof value, "%.0f", f.value);
    else
      std::snprintf(value, sizeof value, "%.17g", f.value);
    o << f.key << " = " << value;
    if (!f.unit.empty()) o << "   # " << f.unit;
    o << "\n";
  }
  return o.str();
}

MatchState parseStateText(const std::string& text, const Model& model) {
  MatchState s = initialState(model);
  std::map<std::string, int> seen;
  std::istringstream in(text);
  std::string raw;
  int line = 0;
  auto fail = [&](const std::string& problem) {
    throw DecodeError("match state text, line " + std::to_string(line) + ": " + problem);
  };
  while (std::getline(in, raw)) {
    ++line;
    const std::string l = trim(raw.substr(0, raw.find('#')));
    if (l.empty()) continue;
    const auto eq = l.find('=');
    if (eq == std::string::npos) fail("expected 'key = value', got '" + l + "'");
    const std::string key = trim(l.substr(0, eq)), value = trim(l.substr(eq + 1));
    double v = 0;
    const char* end = value.data() + value.size();
    const auto [p, ec] = std::from_chars(value.data(), end, v);
    if (value.empty() || ec != std::errc() || p != end || !std::isfinite(v)) fail("'" + value + "' is not a finite number");
    if (seen.contains(key)) fail("'" + key + "' given twice (first on line " + std::to_string(seen[key]) + ")");
    seen[key] = line;
    try {
      setStateField(s, model, key, v);
    } catch (const std::invalid_argument& e) {
      fail(e.what());
    }
  }
  for (const std::string& key : stateFieldKeys(model))
    if (!seen.contains(key)) throw DecodeError("match state text: field '" + key + "' is missing");
  validateState(s, model, "match state text");
  return s;
}

MatchState readStateFile(const std::filesystem::path& path, const Model& model) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot be read");
  std::ostringstream buf;
  buf << in.rdbuf();
  const std::string bytes = buf.str();
  try {
    if (bytes.size() >= 4 && bytes.compare(0, 4, "KMST") == 0)
      return MatchState::fromBytes(std::span(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), model);
    return parseStateText(bytes, model);
  } catch (const DecodeError& e) {
    throw DecodeError(path.string() + ": " + e.what());
  }
}

void writeStateText(const std::filesystem::path& path, const MatchState& s, const Model& model) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << stateText(s, model);
    if (!out) throw std::runtime_error(path.string() + ": cannot be written");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error(path.string() + ": cannot be written (" + ec.message() + ")");
}

}  // namespace kumite
