// vkskel: a glTF scene in, a path-traced image out. Parses the command line, runs the render
// or the skeleton subcommand, and turns every error into one line on stderr.
#include <iostream>

#include "host/cli.h"
#include "host/error.h"
#include "host/preview.h"
#include "host/render.h"
#include "host/skeleton_command.h"
#include "host/vulkan.h"

namespace {

int run(const vkskel::ParseResult& parsed) {
    using Kind = vkskel::ParseResult::Kind;
    if (parsed.kind == Kind::skeleton) return vkskel::run_skeleton_command(parsed.skeleton);
    if (parsed.render.list_devices) {
        vkskel::print_devices();
        return 0;
    }
    vkskel::install_interrupt_handler();
    if (parsed.render.preview) return vkskel::run_preview(parsed.render);
    return vkskel::run_render(parsed.render);
}

}  // namespace

int main(int argc, char** argv) {
    vkskel::ParseResult parsed = vkskel::parse_command_line(argc, argv);
    if (parsed.kind == vkskel::ParseResult::Kind::exit) {
        (parsed.exit_code == 0 ? std::cout : std::cerr) << parsed.message;
        return parsed.exit_code;
    }
    try {
        return run(parsed);
    } catch (const vkskel::Error& e) {
        std::cerr << "vkskel: " << e.what() << "\n";
    } catch (const vk::SystemError& e) {
        std::cerr << "vkskel: Vulkan error: " << e.what() << "\n";
    } catch (const std::bad_alloc&) {
        std::cerr << "vkskel: out of memory\n";
    } catch (const std::exception& e) {
        std::cerr << "vkskel: " << e.what() << "\n";
    }
    return 1;
}
