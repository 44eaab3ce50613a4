#include "client/script.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "client/input_event.h"

namespace kumite::client {
namespace {

class LineParser {
 public:
  LineParser(std::vector<std::string> words, std::string where) : words_(std::move(words)), where_(std::move(where)) {}

  [[noreturn]] void fail(const std::string& problem) const { throw ScriptError(where_ + ": " + problem); }
  bool done() const { return next_ >= words_.size(); }
  std::string peek() const { return done() ? "" : words_[next_]; }

  std::string word(const std::string& what) {
    if (done()) fail("missing " + what);
    return words_[next_++];
  }
  std::string oneOf(const std::string& what, std::initializer_list<const char*> choices) {
    std::string w = word(what);
    for (const char* c : choices)
      if (w == c) return w;
    std::string list;
    for (const char* c : choices) list += std::string(list.empty() ? "" : ", ") + c;
    fail("expected " + what + " (" + list + "), got '" + w + "'");
  }
  double number(const std::string& what) {
    const std::string w = word(what);
    try {
      std::size_t used = 0;
      const double v = std::stod(w, &used);
      if (used == w.size() && std::isfinite(v)) return v;
    } catch (const std::exception&) {
    }
    fail(what + " must be a number, got '" + w + "'");
  }
  long long integer(const std::string& what, long long lo, long long hi) {
    const std::string w = word(what);
    if (w.empty() || w.find_first_not_of("-0123456789") != std::string::npos || w.size() > 12)
      fail(what + " must be a whole number, got '" + w + "'");
    const long long v = std::stoll(w);
    if (v < lo || v > hi) fail(what + " must be between " + std::to_string(lo) + " and " + std::to_string(hi) + ", got " + w);
    return v;
  }
  void end() const {
    if (!done()) fail("unexpected '" + words_[next_] + "' at the end of the line");
  }

 private:
  std::vector<std::string> words_;
  std::string where_;
  std::size_t next_ = 0;
};

bool isNumber(const std::string& w) { return !w.empty() && w.find_first_not_of("-0123456789") == std::string::npos; }

ScriptCommand parseLine(LineParser& p) {
  ScriptCommand c;
  if (const std::string first = p.word("'frame N'"); first != "frame")
    p.fail("a line starts with 'frame N', got '" + first + "'");
  c.frame = static_cast<std::uint32_t>(p.integer("the frame", 0, 100'000'000));
  const std::string verb =
      p.oneOf("a command", {"click", "drag", "key", "press", "wheel", "report", "screenshot", "wait", "quit"});
  if (verb == "click") {
    c.kind = ScriptCommand::Kind::Click;
    c.button = p.oneOf("the mouse button", {"left", "right"}) == "left" ? sf::Mouse::Left : sf::Mouse::Right;
    if (isNumber(p.peek())) {
      c.target = ClickTarget::Pixel;
      c.x = static_cast<int>(p.integer("X", 0, 100000));
      c.y = static_cast<int>(p.integer("Y", 0, 100000));
    } else {
      const std::string t = p.oneOf("what to click", {"head", "chest", "hand", "own"});
      c.target = t == "head"    ? ClickTarget::Head
                 : t == "chest" ? ClickTarget::Chest
                 : t == "hand"  ? ClickTarget::OpponentHand
                                : ClickTarget::OwnHand;
      if (t == "hand" || t == "own") c.hand = p.oneOf("which hand", {"left", "right"}) == "left" ? 0 : 1;
    }
    if (!p.done()) c.shift = p.oneOf("'shift' or the end of the line", {"shift"}) == "shift";
  } else if (verb == "drag") {
    c.kind = ScriptCommand::Kind::Drag;
    c.hand = p.oneOf("which hand", {"left", "right"}) == "left" ? 0 : 1;
    for (int i = 0; i < 3; ++i) c.offset[i] = p.number(i == 0 ? "DX" : i == 1 ? "DY" : "DZ");
    if (c.offset.norm() > 2) p.fail("a drag of more than 2 m cannot be meant");
    if (!p.done()) {
      p.oneOf("'to' or the end of the line", {"to"});
      c.to_target = true;
      c.target = p.oneOf("where to release", {"head", "chest"}) == "head" ? ClickTarget::Head : ClickTarget::Chest;
    }
  } else if (verb == "key" || verb == "press") {
    c.kind = ScriptCommand::Kind::Key;
    const std::string name = p.word("a key name");
    const auto k = keyFromName(name);
    if (!k) p.fail("unknown key '" + name + "'");
    c.key = *k;
    if (verb == "press")
      c.press = true;
    else
      c.down = p.oneOf("'down' or 'up'", {"down", "up"}) == "down";
  } else if (verb == "wheel") {
    c.kind = ScriptCommand::Kind::Wheel;
    c.wheel = static_cast<float>(p.number("the wheel steps"));
  } else if (verb == "report") {
    c.kind = ScriptCommand::Kind::Report;
  } else if (verb == "wait") {
    c.kind = ScriptCommand::Kind::Wait;
    c.path = p.oneOf("what to wait for", {"invite"});
  } else if (verb == "screenshot") {
    c.kind = ScriptCommand::Kind::Screenshot;
    c.path = p.word("a file name");
  } else {
    c.kind = ScriptCommand::Kind::Quit;
  }
  p.end();
  return c;
}

}  // namespace

std::vector<ScriptCommand> parseScript(const std::string& text, const std::string& name) {
  std::vector<ScriptCommand> out;
  std::istringstream in(text);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string s; words >> s;) w.push_back(s);
    if (w.empty()) continue;
    LineParser p(std::move(w), name + ":" + std::to_string(number));
    ScriptCommand c = parseLine(p);
    c.line = number;
    out.push_back(std::move(c));
  }
  std::stable_sort(out.begin(), out.end(), [](const ScriptCommand& a, const ScriptCommand& b) { return a.frame < b.frame; });
  return out;
}

std::vector<ScriptCommand> loadScript(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScriptError(path.string() + ": cannot read the script");
  std::ostringstream s;
  s << in.rdbuf();
  return parseScript(s.str(), path.string());
}

std::vector<ScriptCommand> scriptFrom(const std::vector<ScriptCommand>& all, std::uint32_t start) {
  std::vector<ScriptCommand> rest;
  for (ScriptCommand c : all)
    if (c.frame >= start) {
      c.frame -= start;
      rest.push_back(c);
    }
  return rest;
}

}  // namespace kumite::client
