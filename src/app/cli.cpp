#include "cli.h"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <unistd.h>

namespace kumite::app {

bool stderrIsTerminal() { return isatty(STDERR_FILENO) == 1; }

Progress::Progress(std::string label, std::uint64_t total, bool enabled)
    : label_(std::move(label)), total_(total), enabled_(enabled), start_(std::chrono::steady_clock::now()), last_(start_) {}

void Progress::update(std::uint64_t done) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(250) && done < total_) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double pct = total_ ? 100.0 * double(done) / double(total_) : 100.0;
  const double eta = done ? elapsed * double(total_ - done) / double(done) : 0.0;
  std::fprintf(stderr, "\r%s: %llu/%llu (%.0f%%) elapsed %.1fs ETA %.1fs   ", label_.c_str(),
               static_cast<unsigned long long>(done), static_cast<unsigned long long>(total_), pct, elapsed, eta);
  std::fflush(stderr);
}

void Progress::finish() {
  if (!enabled_) return;
  update(total_);
  std::fprintf(stderr, "\n");
}

void writeFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out << text;
  if (!out) throw std::runtime_error("error writing " + path.string());
}

}  // namespace kumite::app
