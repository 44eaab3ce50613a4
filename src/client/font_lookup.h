#pragma once
// Finds the HUD's fonts with fontconfig: DejaVu Sans when it is installed (the look the HUD
// was laid out with), else the closest scalable font fontconfig knows, so the HUD always has
// text wherever any font is installed.

#include <filesystem>
#include <optional>
#include <string>

namespace kumite::client {

/// Which of the HUD's three faces.
enum class FontRole { Regular, Bold, Mono };

/// The fontconfig pattern asked for `role`, e.g. "DejaVu Sans,sans-serif:weight=bold:scalable=true".
std::string fontPattern(FontRole role);

/// The file of the best scalable font for `role`, or nullopt when fontconfig knows no
/// scalable font at all. `config_file` (a fonts.conf) replaces the user's fontconfig set-up;
/// the tests use it to hide DejaVu.
std::optional<std::filesystem::path> findFont(FontRole role, const std::filesystem::path& config_file = {});

}  // namespace kumite::client
