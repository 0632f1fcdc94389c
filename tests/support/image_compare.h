#pragma once
// Compares a render with a reference of the same scene, with a tolerance taken from their
// variances (both images carry the variance of each pixel's mean): pixels are pooled into
// blocks so the central limit theorem holds for each block mean, each block and channel
// gives z = (test - ref) / sqrt(var_test + var_ref), and the sum of z^2 is tested as
// chi-square with one degree of freedom per (block, channel). Path-traced samples are heavy
// tailed, so a low-spp render underestimates its own variance; the reference's per-sample
// variance, scaled to the test's spp, is the better estimate and is used when larger.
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

Comparison compare_images(const Image& test, uint32_t test_spp, const Image& reference,
                          uint32_t reference_spp, int block);

// The mean of each channel over the image.
double image_mean(const Image& image);

}  // namespace vkskel::test
