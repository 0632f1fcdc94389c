#pragma once
// A headless render from the command line's options to the image and stats files.
#include "host/cli.h"

namespace vkskel {

// Renders as `options` say; returns the exit status (0, or 130 when interrupted). Throws
// vkskel::Error (or vk::SystemError) for anything that stops the render.
int run_render(const Options& options);

// Prints the Vulkan devices, one line each, to stdout.
void print_devices();

// Set by SIGINT: the render stops after the current sample and writes what it has.
void install_interrupt_handler();

}  // namespace vkskel
