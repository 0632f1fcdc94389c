#pragma once
// Compares a render with a reference of the same scene, with a tolerance taken from their
// variances (both images carry the variance of each pixel's mean): pixels are pooled into
// blocks so the central limit theorem holds for each block mean, each block and channel
// gives z = (test - ref) / sqrt(var_test + var_ref), and the sum of z^2 is tested as
// chi-square with one degree of freedom per (block, channel).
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

Comparison compare_images(const Image& test, const Image& reference, int block);

// The mean of each channel over the image.
double image_mean(const Image& image);

}  // namespace vkskel::test
