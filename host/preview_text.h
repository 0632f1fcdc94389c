#pragma once
// The preview's help and status text: items laid out in lines that fit the window, drawn with
// stb_easy_font into an ink mask that the tone-map kernel puts over the top of the image.
#include <cstdint>
#include <string>
#include <vector>

namespace vkskel {

// Words ("12 spp", "N nee", ...) packed greedily into lines no wider than `width` pixels.
std::vector<std::string> wrap_items(const std::vector<std::string>& items, uint32_t width);

// The text buffer of shared/preview.h: [0] the band's rows, then width x rows ink flags.
std::vector<uint32_t> text_band(const std::vector<std::string>& lines, uint32_t width,
                                uint32_t height);

// The size of the text buffer for a window, whatever text it shows (at most kMaxTextLines).
size_t text_band_capacity(uint32_t width, uint32_t height);

inline constexpr uint32_t kMaxTextLines = 4;

}  // namespace vkskel
