// Where the data folder is when no --data is given.

#include <system_error>

#include "kumite/sim/model.h"

namespace kumite {

std::filesystem::path defaultDataDir() {
  // Installed, the program sits in PREFIX/bin and its data in PREFIX/share/kumite/data; the
  // path is taken from the program's own location (/proc/self/exe), not from the folder it
  // was started in nor from the prefix it was configured with, so `cmake --install --prefix`
  // and a moved tree both work.
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    std::filesystem::path installed = (exe.parent_path() / KUMITE_DATA_FROM_BINDIR).lexically_normal();
    if (std::filesystem::is_regular_file(installed / "params.kv", ec)) return installed;
  }
  return KUMITE_DATA_DIR;  // the build tree: the checkout's data/
}

}  // namespace kumite
