#include "client/font_lookup.h"

#include <fontconfig/fontconfig.h>
#include <memory>

namespace kumite::client {
namespace {

// fontconfig's objects, released whatever path the lookup takes.
struct ConfigDeleter {
  void operator()(FcConfig* c) const { FcConfigDestroy(c); }
};
struct PatternDeleter {
  void operator()(FcPattern* p) const { FcPatternDestroy(p); }
};
using ConfigPtr = std::unique_ptr<FcConfig, ConfigDeleter>;
using PatternPtr = std::unique_ptr<FcPattern, PatternDeleter>;

const FcChar8* fc(const char* s) { return reinterpret_cast<const FcChar8*>(s); }

ConfigPtr loadConfig(const std::filesystem::path& config_file) {
  // A configuration of our own (not FcInit's process-wide one): no shared state to clean up.
  if (config_file.empty()) return ConfigPtr(FcInitLoadConfigAndFonts());
  ConfigPtr config(FcConfigCreate());
  if (!config || !FcConfigParseAndLoad(config.get(), fc(config_file.c_str()), FcTrue) || !FcConfigBuildFonts(config.get()))
    return nullptr;
  return config;
}

}  // namespace

std::string fontPattern(FontRole role) {
  switch (role) {
    case FontRole::Regular: return "DejaVu Sans,sans-serif:scalable=true";
    case FontRole::Bold: return "DejaVu Sans,sans-serif:weight=bold:scalable=true";
    case FontRole::Mono: return "DejaVu Sans Mono,monospace:scalable=true";
  }
  return "sans-serif:scalable=true";
}

std::optional<std::filesystem::path> findFont(FontRole role, const std::filesystem::path& config_file) {
  const ConfigPtr config = loadConfig(config_file);
  if (!config) return std::nullopt;
  const PatternPtr pattern(FcNameParse(fc(fontPattern(role).c_str())));
  if (!pattern) return std::nullopt;
  FcConfigSubstitute(config.get(), pattern.get(), FcMatchPattern);
  FcDefaultSubstitute(pattern.get());
  FcResult result = FcResultNoMatch;
  const PatternPtr match(FcFontMatch(config.get(), pattern.get(), &result));
  FcChar8* file = nullptr;
  FcBool scalable = FcFalse;
  // FcFontMatch returns the nearest font whatever it is: take it only if it scales (the HUD
  // draws text from 13 to 60 pixels).
  if (!match || FcPatternGetString(match.get(), FC_FILE, 0, &file) != FcResultMatch || !file) return std::nullopt;
  if (FcPatternGetBool(match.get(), FC_SCALABLE, 0, &scalable) == FcResultMatch && !scalable) return std::nullopt;
  return std::filesystem::path(reinterpret_cast<const char*>(file));
}

}  // namespace kumite::client
