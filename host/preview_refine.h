#pragma once
// Progressive refinement for the preview: sample after sample over the whole image, in pieces
// sized so that one frame's rendering takes about a time budget. Piece sizes adapt to the
// measured speed; the sample index of each pass equals the headless render's, so complete
// passes give the same image.
#include <cstdint>
#include <functional>

namespace vkskel {

struct RefineSettings {
    uint32_t pixels = 0;          // width x height
    uint32_t max_piece = 0;       // the most pixels one call may take (Wavefront::pool_paths)
    uint32_t target_spp = 0;      // stop after this many passes
    double time_limit = 0;        // > 0: also stop after this many seconds of one view
    double frame_budget = 0.066;  // seconds of rendering per frame
};

class Refiner {
public:
    // render(sample, first_pixel, count) adds one sample to a range of pixels.
    using RenderPixels = std::function<void(uint32_t, uint32_t, uint32_t)>;
    using Clock = std::function<double()>;

    Refiner(const RefineSettings& settings, Clock clock);

    // Starts over (a new view, a new film); keeps the measured speed.
    void restart(uint32_t pixels, uint32_t max_piece);

    // Renders pieces until the frame budget is spent (at least one piece unless done()).
    void refine(const RenderPixels& render);

    bool done() const;
    uint32_t complete_passes() const { return m_sample; }
    uint32_t last_piece() const { return m_last_piece; }

private:
    uint32_t next_piece(double remaining) const;

    RefineSettings m_settings;
    Clock m_clock;
    uint32_t m_sample = 0, m_next_pixel = 0, m_last_piece = 0;
    double m_view_start = 0;
    double m_seconds_per_pixel = 0;  // measured; 0 until the first piece
};

}  // namespace vkskel
