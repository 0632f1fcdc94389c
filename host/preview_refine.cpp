#include "host/preview_refine.h"

#include <algorithm>
#include <cmath>

namespace vkskel {
namespace {

// The first piece of a run, before any speed is known, and the smallest piece worth a submit
// (each one records the whole bounce sequence, whatever its size).
constexpr uint32_t kFirstPiece = 4096;
constexpr uint32_t kMinPiece = 1024;

}  // namespace

Refiner::Refiner(const RefineSettings& settings, Clock clock)
    : m_settings(settings), m_clock(std::move(clock)) {
    restart(settings.pixels, settings.max_piece);
}

void Refiner::restart(uint32_t pixels, uint32_t max_piece) {
    m_settings.pixels = pixels;
    m_settings.max_piece = std::max(1u, max_piece);
    m_sample = m_next_pixel = 0;
    m_view_start = m_clock();
}

bool Refiner::done() const {
    if (m_sample >= m_settings.target_spp) return true;
    return m_settings.time_limit > 0 && m_sample > 0 &&
           m_clock() - m_view_start >= m_settings.time_limit;
}

// Pixels that fit in `remaining` seconds at the measured speed, within the bounds.
uint32_t Refiner::next_piece(double remaining) const {
    double fit = m_seconds_per_pixel > 0 ? remaining / m_seconds_per_pixel : double(kFirstPiece);
    double piece = std::clamp(fit, double(kMinPiece), double(m_settings.max_piece));
    return std::min(uint32_t(piece), m_settings.pixels - m_next_pixel);
}

void Refiner::refine(const RenderPixels& render) {
    double start = m_clock();
    for (bool first = true; !done(); first = false) {
        double remaining = m_settings.frame_budget - (m_clock() - start);
        // After the first piece, stop when not even the smallest piece fits in the budget left.
        if (!first && (remaining <= 0 || remaining < kMinPiece * m_seconds_per_pixel)) break;
        uint32_t piece = next_piece(remaining);
        double t = m_clock();
        render(m_sample, m_next_pixel, piece);
        // The speed: a running average, so one slow piece does not halve the next frame's work.
        double per_pixel = (m_clock() - t) / piece;
        m_seconds_per_pixel =
            m_seconds_per_pixel > 0 ? 0.7 * m_seconds_per_pixel + 0.3 * per_pixel : per_pixel;
        m_last_piece = piece;
        m_next_pixel += piece;
        if (m_next_pixel >= m_settings.pixels) m_next_pixel = 0, ++m_sample;
    }
}

}  // namespace vkskel
