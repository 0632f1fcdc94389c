#include "host/progress.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace vkskel {
namespace {

constexpr int kBarWidth = 24;

// printf-style formatting into a std::string, for short status texts.
template <typename... Args>
std::string format(const char* pattern, Args... args) {
    char buffer[128];
    std::snprintf(buffer, sizeof buffer, pattern, args...);
    return buffer;
}

}  // namespace

double monotonic_seconds() {
    using namespace std::chrono;
    return duration<double>(steady_clock::now().time_since_epoch()).count();
}

bool stderr_is_terminal() {
    return ::isatty(STDERR_FILENO) == 1;
}

std::string format_duration(double seconds) {
    if (!std::isfinite(seconds) || seconds < 0) return "--";
    if (seconds < 60) return format("%.1fs", seconds);
    auto whole = static_cast<long long>(seconds);
    if (whole < 3600) return format("%lldm%02llds", whole / 60, whole % 60);
    return format("%lldh%02lldm", whole / 3600, whole / 60 % 60);
}

Progress::Progress(std::ostream& out, bool is_terminal, const ProgressSettings& settings,
                   Clock clock)
    : m_out(out),
      m_is_terminal(is_terminal),
      m_settings(settings),
      m_clock(std::move(clock)),
      m_start(m_clock()),
      m_last_print(m_start) {
    m_settings.pixels = std::max<uint64_t>(m_settings.pixels, 1);
}

void Progress::update(uint64_t samples_done, uint64_t rays_done) {
    if (m_settings.quiet || m_finished) return;
    double now = m_clock();
    double elapsed = now - m_start;
    // On a terminal: redraw the bar in place, at most every redraw_interval.
    if (m_is_terminal) {
        if (m_printed && now - m_last_print < m_settings.redraw_interval) return;
        double fraction = fraction_done(samples_done, elapsed);
        m_out << '\r' << bar(fraction) << ' ' << status_text(samples_done, rays_done, elapsed)
              << "\x1b[K" << std::flush;
    } else {
        // Otherwise: one plain line every line_interval.
        if (now - m_last_print < m_settings.line_interval) return;
        m_out << "vkskel: " << status_text(samples_done, rays_done, elapsed) << '\n' << std::flush;
    }
    m_printed = true;
    m_last_print = now;
}

void Progress::finish(uint64_t samples_done, uint64_t rays_done) {
    if (m_settings.quiet || m_finished) return;
    m_finished = true;
    double elapsed = m_clock() - m_start;
    double mrays = elapsed > 0 ? double(rays_done) / elapsed * 1e-6 : 0.0;
    // Clear the bar, then one summary line.
    if (m_is_terminal && m_printed) m_out << "\r\x1b[K";
    m_out << "vkskel: " << spp_text(samples_done) << " spp in " << format_duration(elapsed) << ", "
          << format("%.1f", mrays) << " Mrays/s\n"
          << std::flush;
}

std::string Progress::status_text(uint64_t samples_done, uint64_t rays_done, double elapsed) const {
    double mrays = elapsed > 0 ? double(rays_done) / elapsed * 1e-6 : 0.0;
    double fraction = fraction_done(samples_done, elapsed);
    double left = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : -1.0;
    // With a time limit, what is left is bounded by it too.
    if (m_settings.time_limit > 0) {
        double by_time = std::max(0.0, m_settings.time_limit - elapsed);
        left = left < 0 ? by_time : std::min(left, by_time);
    }
    std::string target = m_settings.spp > 0 ? "/" + std::to_string(m_settings.spp) : "";
    return spp_text(samples_done) + target + " spp  " + format("%.1f", mrays) + " Mrays/s  " +
           format_duration(elapsed) + " elapsed  " + format_duration(left) + " left";
}

std::string Progress::bar(double fraction) const {
    int filled = int(std::lround(std::clamp(fraction, 0.0, 1.0) * kBarWidth));
    return "[" + std::string(size_t(filled), '#') + std::string(size_t(kBarWidth - filled), '-') +
           "] " + format("%3d%%", int(std::clamp(fraction, 0.0, 1.0) * 100.0));
}

double Progress::fraction_done(uint64_t samples_done, double elapsed) const {
    double fraction = 0.0;
    if (m_settings.spp > 0)
        fraction = double(samples_done) / (double(m_settings.pixels) * m_settings.spp);
    if (m_settings.time_limit > 0) fraction = std::max(fraction, elapsed / m_settings.time_limit);
    return std::clamp(fraction, 0.0, 1.0);
}

std::string Progress::spp_text(uint64_t samples_done) const {
    // Whole passes print as integers, partial ones with one decimal.
    if (samples_done % m_settings.pixels == 0)
        return std::to_string(samples_done / m_settings.pixels);
    return format("%.1f", double(samples_done) / double(m_settings.pixels));
}

}  // namespace vkskel
