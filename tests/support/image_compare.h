#pragma once
// Compares a render with a reference of the same scene, with a tolerance taken from their
// variances (both images carry the variance of each pixel's mean): pixels are pooled into
// blocks so the central limit theorem holds for each block mean, each block and channel
// gives z = (test - ref) / sqrt(var_test + var_ref), and the sum of z^2 is tested as
// chi-square with one degree of freedom per (block, channel). Path-traced samples are heavy
// tailed: a low-spp render misjudges its own variance, so the reference's per-sample variance
// (from many more samples), scaled to the test's spp, stands for it when both images come from
// the same estimator; and each z is clamped to +-4 so that one rare bright sample cannot fail
// an image while a systematic shift still does.
#include <string>

#include "host/image.h"

namespace vkskel::test {

struct Comparison {
    double statistic = 0;  // sum of z^2
    int dof = 0;
    double p_value = 1;
    double mean_ratio = 1;  // mean(test) / mean(ref), for messages
    std::string describe() const;
};

enum class TestVariance {
    from_reference,  // the test renders with the reference's estimator
    own,             // another estimator (NEE off, other sampling): its own variance, or the
                     // reference's scaled to the test's spp where that is larger
};

Comparison compare_images(const Image& test, uint32_t test_spp, const Image& reference,
                          uint32_t reference_spp, int block, TestVariance variance);

// The test's per-pixel variance, raised where smaller to the per-sample variance of a like
// estimator (a reference of many more samples) scaled to the test's spp: a short render of a
// heavy-tailed estimator misjudges its own.
Image with_variance_at_least(const Image& test, uint32_t test_spp, const Image& like,
                             uint32_t like_spp);

// The mean of each channel over the image.
double image_mean(const Image& image);

// An EXR render and the samples per pixel its header records.
struct Render {
    Image image;
    uint32_t spp = 0;
};

Render read_render(const std::string& path);

}  // namespace vkskel::test
