#include "support/image_compare.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "host/output_exr.h"
#include "stats/chi2.h"

namespace vkskel::test {
namespace {

const double MAX_Z = 4.0;

// Block sums of value and variance for one channel.
struct BlockSum {
    double value = 0, variance = 0;
};

BlockSum block_sum(const Image& image, int bx, int by, int block, int channel) {
    BlockSum sum;
    for (int y = by * block; y < (by + 1) * block; ++y)
        for (int x = bx * block; x < (bx + 1) * block; ++x) {
            size_t i = 3 * (size_t(y) * image.width + x) + channel;
            sum.value += image.rgb[i];
            sum.variance += image.variance[i];
        }
    return sum;
}

// The test's variance per pixel, from the reference's per-sample variance (estimated from many
// more samples) scaled to the test's spp: that alone for the same estimator (the test's own
// where the reference saw none); for another estimator the larger of that and its own.
Image with_reference_variance(const Image& test, uint32_t test_spp, const Image& ref,
                              uint32_t ref_spp, TestVariance source) {
    if (source == TestVariance::own) return with_variance_at_least(test, test_spp, ref, ref_spp);
    Image v = test;
    double scale = double(ref_spp) / double(std::max(test_spp, 1u));
    for (size_t i = 0; i < v.variance.size(); ++i) {
        double scaled = scale * ref.variance[i];
        if (scaled > 0) v.variance[i] = float(scaled);
    }
    return v;
}

}  // namespace

Image with_variance_at_least(const Image& test, uint32_t test_spp, const Image& like,
                             uint32_t like_spp) {
    Image v = test;
    double scale = double(like_spp) / double(std::max(test_spp, 1u));
    for (size_t i = 0; i < v.variance.size(); ++i)
        v.variance[i] = float(std::max(scale * like.variance[i], double(test.variance[i])));
    return v;
}

std::string Comparison::describe() const {
    std::ostringstream s;
    s << "chi2 " << statistic << " on " << dof << " dof, p = " << p_value
      << ", mean ratio test/ref = " << mean_ratio;
    return s.str();
}

double image_mean(const Image& image) {
    double sum = 0;
    for (float v : image.rgb) sum += v;
    return image.rgb.empty() ? 0 : sum / double(image.rgb.size());
}

Comparison compare_images(const Image& test_image, uint32_t test_spp, const Image& ref,
                          uint32_t ref_spp, int block, TestVariance source) {
    if (test_image.width != ref.width || test_image.height != ref.height)
        throw std::runtime_error("compare_images: sizes differ");
    if (test_image.variance.empty() || ref.variance.empty())
        throw std::runtime_error("compare_images: an image has no variance layer");
    Image test = with_reference_variance(test_image, test_spp, ref, ref_spp, source);
    Comparison c;
    for (int by = 0; by < int(test.height) / block; ++by)
        for (int bx = 0; bx < int(test.width) / block; ++bx)
            for (int channel = 0; channel < 3; ++channel) {
                BlockSum t = block_sum(test, bx, by, block, channel);
                BlockSum r = block_sum(ref, bx, by, block, channel);
                double variance = t.variance + r.variance;
                if (variance <= 0) {
                    // Both blocks are noise-free (black): they must agree exactly.
                    if (std::abs(t.value - r.value) > 1e-6 * (1 + std::abs(r.value))) c.statistic += 1e6;
                    continue;
                }
                // Winsorized at |z| = 4: one firefly cannot fail the image, a shift still does.
                double z = std::clamp((t.value - r.value) / std::sqrt(variance), -MAX_Z, MAX_Z);
                c.statistic += z * z;
                ++c.dof;
            }
    c.p_value = c.dof ? stats::chi2_survival(c.statistic, c.dof) : 1.0;
    double ref_mean = image_mean(ref);
    c.mean_ratio = ref_mean > 0 ? image_mean(test_image) / ref_mean : 1.0;
    return c;
}

Render read_render(const std::string& path) {
    Render r;
    ImageMetadata meta;
    r.image = read_exr(path, &meta);
    r.spp = meta.spp;
    return r;
}

}  // namespace vkskel::test
