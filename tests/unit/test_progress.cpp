// The progress reporter, driven by a fake clock into a string stream.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "host/progress.h"

using namespace vkskel;

namespace {

constexpr uint64_t kPixels = 1000;

// A Progress over a stream and a clock that the test moves by hand.
struct Harness {
    explicit Harness(bool terminal, ProgressSettings settings = make_settings())
        : progress(out, terminal, settings, [this] { return now; }) {}
    static ProgressSettings make_settings() {
        ProgressSettings s;
        s.pixels = kPixels;
        s.spp = 64;
        return s;
    }
    std::string text() const { return out.str(); }
    size_t count(char c) const {
        std::string t = text();
        return size_t(std::count(t.begin(), t.end(), c));
    }
    size_t lines() const { return count('\n'); }

    double now = 100.0;
    std::ostringstream out;
    Progress progress;
};

}  // namespace

TEST(Progress, FormatDuration) {
    EXPECT_EQ(format_duration(12.34), "12.3s");
    EXPECT_EQ(format_duration(125.0), "2m05s");
    EXPECT_EQ(format_duration(3725.0), "1h02m");
    EXPECT_EQ(format_duration(-1.0), "--");
}

// Not a terminal: one plain line every 5 s with spp, Mrays/s, elapsed and time left.
TEST(Progress, PlainLineEveryFewSeconds) {
    Harness h(false);
    h.now += 1.0;
    h.progress.update(kPixels * 8, 10'000'000);
    EXPECT_EQ(h.text(), "");
    h.now = 105.1;
    h.progress.update(kPixels * 32, 51'000'000);
    EXPECT_EQ(h.text(), "vkskel: 32/64 spp  10.0 Mrays/s  5.1s elapsed  5.1s left\n");
    h.now = 106.0;
    h.progress.update(kPixels * 40, 60'000'000);
    EXPECT_EQ(h.lines(), 1u);
    h.now = 110.2;
    h.progress.update(kPixels * 60, 80'000'000);
    EXPECT_EQ(h.lines(), 2u);
    EXPECT_EQ(h.text().find('\r'), std::string::npos);
}

// A terminal: the bar is redrawn in place (carriage return, clear to end of line, no newline).
TEST(Progress, TerminalBarRedrawnInPlace) {
    Harness h(true);
    h.now += 2.0;
    h.progress.update(kPixels * 32, 20'000'000);
    EXPECT_EQ(h.text(),
              "\r[############------------]  50% 32/64 spp  10.0 Mrays/s  2.0s elapsed  2.0s left"
              "\x1b[K");
    h.now += 0.01;  // too soon to redraw
    h.progress.update(kPixels * 33, 20'000'000);
    h.now += 1.0;
    h.progress.update(kPixels * 48, 30'000'000);
    EXPECT_EQ(h.count('\r'), 2u);
    EXPECT_EQ(h.lines(), 0u);
}

// finish(): the bar is cleared and one summary line follows; only once.
TEST(Progress, FinishPrintsSummaryOnce) {
    Harness h(true);
    h.now += 1.0;
    h.progress.update(kPixels * 10, 1'000'000);
    h.now += 3.0;
    h.progress.finish(kPixels * 64, 40'000'000);
    h.progress.finish(kPixels * 64, 40'000'000);
    std::string text = h.text();
    std::string summary = "\r\x1b[Kvkskel: 64 spp in 4.0s, 10.0 Mrays/s\n";
    ASSERT_GE(text.size(), summary.size());
    EXPECT_EQ(text.substr(text.size() - summary.size()), summary);
    EXPECT_EQ(h.lines(), 1u);
}

// --quiet: nothing at all, terminal or not.
TEST(Progress, QuietPrintsNothing) {
    for (bool terminal : {false, true}) {
        ProgressSettings s = Harness::make_settings();
        s.quiet = true;
        Harness h(terminal, s);
        for (int i = 1; i <= 20; ++i) {
            h.now += 1.0;
            h.progress.update(kPixels * i, 1000 * i);
        }
        h.progress.finish(kPixels * 20, 20000);
        EXPECT_EQ(h.text(), "");
    }
}

// A --time-only run: no spp target; the time limit gives the fraction and time left;
// partial passes print with a decimal.
TEST(Progress, TimeLimitWithoutSppTarget) {
    ProgressSettings s = Harness::make_settings();
    s.spp = 0;
    s.time_limit = 10.0;
    Harness h(false, s);
    h.now += 6.0;
    h.progress.update(kPixels * 3 / 2, 6'000'000);
    EXPECT_EQ(h.text(), "vkskel: 1.5 spp  1.0 Mrays/s  6.0s elapsed  4.0s left\n");
}
