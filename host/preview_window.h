#pragma once
// GLFW for the preview: the library's lifetime, one window without a client API, its Vulkan
// surface, and the input it collects between frames; plus the scripted input of
// --preview-keys, so that tests press keys deterministically.
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "host/vulkan.h"

struct GLFWwindow;

namespace vkskel {

// Throws vkskel::Error unless DISPLAY or WAYLAND_DISPLAY is set (checked before GLFW starts).
void check_display();

// glfwInit .. glfwTerminate; throws vkskel::Error when the display cannot be opened.
class Glfw {
public:
    Glfw();
    ~Glfw();
    Glfw(const Glfw&) = delete;
    Glfw& operator=(const Glfw&) = delete;

    // The instance extensions a window surface needs.
    std::vector<std::string> instance_extensions() const;
};

// What came from the user since the last Window::take_input.
struct Input {
    std::vector<int> pressed;  // GLFW key codes, in order
    glm::vec2 drag{0.0f};      // cursor motion with the left button held, in pixels
    float wheel = 0;           // scroll steps, > 0 away from the user
};

class Window {
public:
    Window(uint32_t width, uint32_t height, const std::string& title);
    ~Window();
    Window(const Window&) = delete;
    Window& operator=(const Window&) = delete;

    vk::raii::SurfaceKHR create_surface(const vk::raii::Instance& instance) const;
    vk::Extent2D framebuffer_size() const;
    bool should_close() const;
    bool key_down(int key) const;
    void set_title(const std::string& title);
    void set_size(uint32_t width, uint32_t height);
    Input take_input();

private:
    static void on_key(GLFWwindow* window, int key, int scancode, int action, int mods);
    static void on_cursor(GLFWwindow* window, double x, double y);
    static void on_scroll(GLFWwindow* window, double x, double y);

    GLFWwindow* m_window = nullptr;
    Input m_input;
    glm::dvec2 m_cursor{0.0};
};

// One scripted event of --preview-keys: a key (a GLFW key code), a new window size or a left
// drag, before frame `frame`.
struct ScriptedInput {
    uint32_t frame = 0;
    int key = 0;                     // 0 for a resize or a drag
    uint32_t width = 0, height = 0;  // the resize (0 for a drag)
    glm::vec2 drag{0.0f};            // the drag, in window pixels
    bool capture = false;            // save the frame as shown (a test's view of the window)
};

// Parses "FRAME:KEY,..." where KEY is a letter or digit, plus, minus, esc, size=WxH,
// drag=DXxDY (a left drag that orbits the camera) or capture (the frame shown, as a PPM file).
// Throws vkskel::Error naming the bad item.
std::vector<ScriptedInput> parse_preview_keys(const std::string& spec);

}  // namespace vkskel

namespace vkskel {

// Handles the window system's events (into the windows' Input): waits up to `seconds` for
// one, or only polls when it is 0.
void poll_events(double seconds);

}  // namespace vkskel
