#include "kv_file.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "kumite/sim/errors.h"

namespace kumite {

DataError::DataError(const std::string& file, int line, const std::string& field, const std::string& problem)
    : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                         (field.empty() ? std::string() : field + ": ") + problem) {}

}  // namespace kumite

namespace kumite::detail {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> splitWords(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

bool parseDouble(const std::string& w, double& out) {
  const char* end = w.data() + w.size();
  auto [p, ec] = std::from_chars(w.data(), end, out);
  return ec == std::errc() && p == end && std::isfinite(out);
}

}  // namespace

KvFile KvFile::read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(path.string(), 0, "", "cannot be read (missing or not accessible)");
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str(), path.string());
}

KvFile KvFile::parse(const std::string& text, const std::string& name) {
  KvFile f;
  f.name_ = name;
  f.sections_.push_back(KvSection{});
  std::istringstream in(text);
  std::string raw;
  int line = 0;
  while (std::getline(in, raw)) {
    ++line;
    const auto hash = raw.find('#');
    const std::string s = trim(hash == std::string::npos ? raw : raw.substr(0, hash));
    if (s.empty()) continue;
    if (s.front() == '[') {
      if (s.back() != ']') throw DataError(name, line, "", "section header must end with ']'");
      const auto words = splitWords(s.substr(1, s.size() - 2));
      if (words.empty() || words.size() > 2) throw DataError(name, line, "", "section header must be [type] or [type name]");
      KvSection sec;
      sec.type = words[0];
      sec.name = words.size() > 1 ? words[1] : "";
      sec.line = line;
      for (const auto& other : f.sections_)
        if (other.type == sec.type && other.name == sec.name)
          throw DataError(name, line, "", "section [" + s.substr(1, s.size() - 2) + "] appears twice");
      f.sections_.push_back(std::move(sec));
      continue;
    }
    const auto eq = s.find('=');
    if (eq == std::string::npos) throw DataError(name, line, "", "expected 'key = value' or '[section]'");
    KvEntry e{trim(s.substr(0, eq)), trim(s.substr(eq + 1)), line};
    if (e.key.empty() || e.key.find_first_of(" \t") != std::string::npos)
      throw DataError(name, line, "", "malformed key '" + e.key + "'");
    if (e.value.empty()) throw DataError(name, line, e.key, "has no value");
    auto& cur = f.sections_.back();
    for (const auto& other : cur.entries)
      if (other.key == e.key)
        throw DataError(name, line, f.field(cur, e.key), "given twice (first on line " + std::to_string(other.line) + ")");
    cur.entries.push_back(std::move(e));
  }
  return f;
}

std::string KvFile::field(const KvSection& s, const std::string& key) const {
  if (s.type.empty()) return key;
  return s.type + (s.name.empty() ? "" : "." + s.name) + "." + key;
}

void KvFile::fail(const KvSection& s, const std::string& key, const std::string& problem) const {
  int line = s.line;
  for (const auto& e : s.entries)
    if (e.key == key) line = e.line;
  throw DataError(name_, line, field(s, key), problem);
}

const KvSection& KvFile::section(const std::string& type, const std::string& name) const {
  for (const auto& s : sections_)
    if (s.type == type && (name.empty() || s.name == name)) return s;
  throw DataError(name_, 0, "", "missing section [" + type + (name.empty() ? "" : " " + name) + "]");
}

bool KvFile::has(const KvSection& s, const std::string& key) const {
  for (const auto& e : s.entries)
    if (e.key == key) return true;
  return false;
}

const KvEntry& KvFile::entry(const KvSection& s, const std::string& key) const {
  for (const auto& e : s.entries)
    if (e.key == key) {
      e.used = true;
      return e;
    }
  fail(s, key, "missing");
}

double KvFile::number(const KvSection& s, const std::string& key) const {
  double v = 0;
  if (!parseDouble(entry(s, key).value, v)) fail(s, key, "must be a finite number, got '" + entry(s, key).value + "'");
  return v;
}

int KvFile::integer(const KvSection& s, const std::string& key) const {
  const std::string& w = entry(s, key).value;
  int v = 0;
  auto [p, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
  if (ec != std::errc() || p != w.data() + w.size()) fail(s, key, "must be an integer, got '" + w + "'");
  return v;
}

std::vector<double> KvFile::numbers(const KvSection& s, const std::string& key, std::size_t n) const {
  const auto words = splitWords(entry(s, key).value);
  if (words.size() != n)
    fail(s, key, "needs " + std::to_string(n) + " number" + (n == 1 ? "" : "s") + ", got " + std::to_string(words.size()));
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i)
    if (!parseDouble(words[i], out[i]))
      fail(s, key, "value " + std::to_string(i + 1) + " must be a finite number, got '" + words[i] + "'");
  return out;
}

Eigen::Vector3d KvFile::vec3(const KvSection& s, const std::string& key) const {
  const auto v = numbers(s, key, 3);
  return {v[0], v[1], v[2]};
}

std::string KvFile::word(const KvSection& s, const std::string& key) const {
  const auto words = splitWords(entry(s, key).value);
  if (words.size() != 1) fail(s, key, "must be one word, got '" + entry(s, key).value + "'");
  return words[0];
}

void KvFile::rejectUnused() const {
  for (const auto& s : sections_) {
    for (const auto& e : s.entries)
      if (!e.used) throw DataError(name_, e.line, field(s, e.key), "unknown key");
  }
}

}  // namespace kumite::detail
