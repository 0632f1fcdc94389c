#include "host/preview_text.h"

#include <algorithm>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <stb/stb_easy_font.h>
#pragma GCC diagnostic pop

namespace vkskel {
namespace {

constexpr uint32_t kLineHeight = 12;  // stb_easy_font's line spacing, in pixels
constexpr uint32_t kMargin = 4;
constexpr const char* kGap = "   ";

// The band's rows for `lines` lines, within the window.
uint32_t band_rows(size_t lines, uint32_t height) {
    if (lines == 0) return 0;
    return std::min<uint32_t>(height, uint32_t(lines) * kLineHeight + kMargin);
}

uint32_t text_width(std::string text) {
    return uint32_t(stb_easy_font_width(text.data()));
}

// Sets the ink of every pixel the quads of `text` at (x, y) cover, clipped to the band.
void draw_line(std::string text, float x, float y, uint32_t width, uint32_t rows, uint32_t* ink) {
    std::vector<char> vertices(256 * (text.size() + 1));
    int quads =
        stb_easy_font_print(x, y, text.data(), nullptr, vertices.data(), int(vertices.size()));
    const float* v = reinterpret_cast<const float*>(vertices.data());
    for (int q = 0; q < quads; ++q) {
        // Four vertices of 16 bytes (x, y, z, colour); corners 0 and 2 are opposite.
        const float* a = v + 16 * q;
        const float* b = a + 8;
        uint32_t x0 = uint32_t(std::max(0.0f, a[0])), y0 = uint32_t(std::max(0.0f, a[1]));
        uint32_t x1 = std::min(width, uint32_t(std::max(0.0f, b[0])));
        uint32_t y1 = std::min(rows, uint32_t(std::max(0.0f, b[1])));
        for (uint32_t py = y0; py < y1; ++py)
            for (uint32_t px = x0; px < x1; ++px) ink[py * width + px] = 1;
    }
}

}  // namespace

std::vector<std::string> wrap_items(const std::vector<std::string>& items, uint32_t width) {
    std::vector<std::string> lines;
    for (const std::string& item : items) {
        std::string joined = lines.empty() ? item : lines.back() + kGap + item;
        if (!lines.empty() && text_width(joined) + 2 * kMargin <= width)
            lines.back() = joined;
        else
            lines.push_back(item);
    }
    if (lines.size() > kMaxTextLines) lines.resize(kMaxTextLines);
    return lines;
}

size_t text_band_capacity(uint32_t width, uint32_t height) {
    return 1 + size_t(width) * band_rows(kMaxTextLines, height);
}

std::vector<uint32_t> text_band(const std::vector<std::string>& lines, uint32_t width,
                                uint32_t height) {
    size_t count = std::min<size_t>(lines.size(), kMaxTextLines);
    uint32_t rows = band_rows(count, height);
    std::vector<uint32_t> band(1 + size_t(width) * rows, 0);
    band[0] = rows;
    for (size_t i = 0; i < count; ++i)
        draw_line(lines[i], float(kMargin), float(kMargin / 2 + i * kLineHeight), width, rows,
                  band.data() + 1);
    return band;
}

}  // namespace vkskel
