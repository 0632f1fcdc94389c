#pragma once
// Render progress on stderr: a bar redrawn in place on a terminal, a plain line every few
// seconds otherwise, nothing when quiet. Time-based and single-threaded: the render loop calls
// update() between waves and finish() once at the end.
#include <cstdint>
#include <functional>
#include <ostream>
#include <string>

namespace vkskel {

struct ProgressSettings {
    uint64_t pixels = 1;           // pixel samples per sample pass (width × height)
    uint32_t spp = 0;              // target samples per pixel; 0 = none (a --time-only run)
    double time_limit = 0;         // seconds (--time); 0 = none
    bool quiet = false;            // --quiet: print nothing at all
    double line_interval = 5;      // seconds between plain lines (not a terminal)
    double redraw_interval = 0.1;  // seconds between bar redraws (a terminal)
};

// Seconds on a monotonic clock.
double monotonic_seconds();

// Whether stderr is a terminal.
bool stderr_is_terminal();

// "12.3s", "4m05s", "1h02m".
std::string format_duration(double seconds);

class Progress {
public:
    using Clock = std::function<double()>;

    Progress(std::ostream& out, bool is_terminal, const ProgressSettings& settings,
             Clock clock = monotonic_seconds);

    // Reports pixel samples and rays done so far; prints when it is time to.
    void update(uint64_t samples_done, uint64_t rays_done);

    // Prints the final summary line (once; later calls do nothing).
    void finish(uint64_t samples_done, uint64_t rays_done);

private:
    std::string status_text(uint64_t samples_done, uint64_t rays_done, double elapsed) const;
    std::string bar(double fraction) const;
    double fraction_done(uint64_t samples_done, double elapsed) const;
    std::string spp_text(uint64_t samples_done) const;

    std::ostream& m_out;
    bool m_is_terminal;
    ProgressSettings m_settings;
    Clock m_clock;
    double m_start;
    double m_last_print;
    bool m_printed = false;
    bool m_finished = false;
};

}  // namespace vkskel
