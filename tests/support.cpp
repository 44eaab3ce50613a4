#include "support.h"

#include <catch2/catch.hpp>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "kumite/sim/errors.h"

namespace kumite::test {

const Model& builtinModel() {
  static const Model model = loadModel(defaultDataDir());
  return model;
}

ScratchDir::ScratchDir() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "kumite-test-XXXXXX").string();
  if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
  path_ = tmpl;
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

void copyBuiltinData(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  for (const auto& e : std::filesystem::directory_iterator(defaultDataDir()))
    if (e.is_regular_file())
      std::filesystem::copy_file(e.path(), dir / e.path().filename(), std::filesystem::copy_options::overwrite_existing);
}

std::string readFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void replaceInFile(const std::filesystem::path& file, const std::string& from, const std::string& to) {
  std::string text = readFile(file);
  const auto pos = text.find(from);
  INFO("looking for '" << from << "' in " << file);
  REQUIRE(pos != std::string::npos);
  text.replace(pos, from.size(), to);
  std::ofstream(file, std::ios::binary) << text;
}

std::string loadErrorWithEdit(const std::string& file, const std::string& from, const std::string& to) {
  ScratchDir dir;
  copyBuiltinData(dir.path());
  replaceInFile(dir.path() / file, from, to);
  try {
    loadModel(dir.path());
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}

}  // namespace kumite::test
