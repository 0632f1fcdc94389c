#pragma once
// 8-bit PNG output (stb_image_write): exposure 2^EV, then the piecewise sRGB curve.
#include <cstdint>
#include <string>

#include "host/image.h"

namespace vkskel {

// The sRGB transfer curve (IEC 61966-2-1) of a linear value, clamped to [0, 1].
float linear_to_srgb(float linear);

// One linear value -> 8 bit: exposure, sRGB curve, clamp, round.
uint8_t encode_srgb8(float linear, float exposure_ev);

// Writes the RGB layer of image to path atomically. Throws vkskel::Error on failure.
void write_png(const std::string& path, const Image& image, float exposure_ev);

// Picks the format by the extension of path (.exr or .png, any case); refuses others.
void write_image(const std::string& path, const Image& image, const ImageMetadata& meta,
                 float exposure_ev);

}  // namespace vkskel
