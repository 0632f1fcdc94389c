#pragma once
// The windowed preview (--preview): the render of run_render, refined progressively in a GLFW
// window on the same Vulkan device, with a camera to move, keys for the sampling strategy,
// NEE, exposure and screenshots, and a help and status line drawn over the image.
#include "host/cli.h"

namespace vkskel {

// Opens the window and refines until it is closed (Esc, the window's close button, SIGINT or
// --preview-frames); then writes --screenshot and, when given, --out. Returns the exit status.
// Throws vkskel::Error when there is no display or no device that can present to it.
int run_preview(const Options& options);

}  // namespace vkskel
