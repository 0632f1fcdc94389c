#pragma once
// OpenEXR output: float32 R, G, B plus the layers albedo.R/G/B, normal.X/Y/Z and depth.Z where
// the image has them, and the header attributes vkskel.spp/seed/version/scene/sampling.
#include <string>

#include "host/image.h"

namespace vkskel {

// Writes image to path atomically. Throws vkskel::Error on an inconsistent image or I/O failure.
void write_exr(const std::string& path, const Image& image, const ImageMetadata& meta);

// Reads an EXR written by write_exr (or any scanline EXR with R, G, B). Layers that are missing
// stay empty; when meta is given, the vkskel.* attributes found are stored there.
Image read_exr(const std::string& path, ImageMetadata* meta = nullptr);

}  // namespace vkskel
