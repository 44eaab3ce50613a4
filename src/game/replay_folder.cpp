#include "game/replay_folder.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>

namespace kumite {
namespace {

bool isRecordName(const std::filesystem::path& p) { return p.extension() == ".kmr" && p.filename().string().size() > 16; }

}  // namespace

std::optional<std::filesystem::path> replayFolder() {
  if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg && *xdg == '/')
    return std::filesystem::path(xdg) / "kumite" / "replays";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::filesystem::path(home) / ".local" / "share" / "kumite" / "replays";
  return std::nullopt;
}

std::string replayFileName(std::time_t when, const std::array<std::string, 2>& names) {
  std::tm tm{};
  localtime_r(&when, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
  std::string name = std::string(stamp) + "-" + names[0] + "-vs-" + names[1];
  for (char& c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '-';
  return name.substr(0, 100) + ".kmr";
}

std::vector<std::filesystem::path> listReplays(const std::filesystem::path& folder) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(folder, ec))
    if (e.is_regular_file(ec) && isRecordName(e.path())) files.push_back(e.path());
  // The names start with the time: newest first is reverse name order.
  std::sort(files.begin(), files.end(), [](const auto& a, const auto& b) { return a.filename() > b.filename(); });
  return files;
}

std::filesystem::path saveToReplayFolder(const std::filesystem::path& folder, const Record& record, std::time_t when,
                                         std::size_t keep) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw std::runtime_error("cannot create the replays folder " + folder.string() + ": " + ec.message());
  const std::array<std::string, 2> names = record.header().names;
  const std::string base = replayFileName(when, names);
  std::filesystem::path path = folder / base;
  // Two matches saved in the same second (a quick restart) get distinct names.
  for (int n = 2; std::filesystem::exists(path, ec); ++n)
    path = folder / (base.substr(0, base.size() - 4) + "-" + std::to_string(n) + ".kmr");
  saveRecord(path, record);
  const auto files = listReplays(folder);
  for (std::size_t i = keep; i < files.size(); ++i) std::filesystem::remove(files[i], ec);
  return path;
}

}  // namespace kumite
