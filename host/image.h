#pragma once
// A rendered image as the host hands it to the writers: linear float RGB plus the optional
// auxiliary layers, and the metadata recorded in the EXR header (DESIGN.md §3).
#include <cstdint>
#include <string>
#include <vector>

namespace vkskel {

struct Image {
    uint32_t width = 0;
    uint32_t height = 0;
    std::vector<float> rgb;       // 3 per pixel, rows top to bottom
    std::vector<float> albedo;    // 3 per pixel, or empty when absent
    std::vector<float> normal;    // 3 per pixel (X, Y, Z), or empty when absent
    std::vector<float> depth;     // 1 per pixel, or empty when absent
    std::vector<float> variance;  // 3 per pixel: the variance of each pixel's mean, or empty
    std::vector<float> skeleton;  // 3 per pixel: a colour per skeleton node of the first hit, or empty
};

struct ImageMetadata {
    uint32_t spp = 0;  // the samples per pixel the image really has
    uint64_t seed = 0;
    std::string version;
    std::string scene;
    std::string sampling;
};

}  // namespace vkskel
