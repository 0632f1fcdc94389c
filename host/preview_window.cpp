#include "host/preview_window.h"

#include <cstdlib>
#include <sstream>

#define GLFW_INCLUDE_NONE
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include "host/error.h"

namespace vkskel {
namespace {

bool has_env(const char* name) {
    const char* value = std::getenv(name);
    return value && *value;
}

// The last GLFW error's description, for messages.
std::string glfw_error() {
    const char* description = nullptr;
    glfwGetError(&description);
    return description ? description : "unknown GLFW error";
}

Window& owner(GLFWwindow* window) {
    return *static_cast<Window*>(glfwGetWindowUserPointer(window));
}

// A key name of --preview-keys as a GLFW key code; 0 when unknown.
int key_code(const std::string& name) {
    if (name.size() == 1 && name[0] >= 'a' && name[0] <= 'z') return GLFW_KEY_A + (name[0] - 'a');
    if (name.size() == 1 && name[0] >= '0' && name[0] <= '9') return GLFW_KEY_0 + (name[0] - '0');
    if (name == "plus") return GLFW_KEY_KP_ADD;
    if (name == "minus") return GLFW_KEY_MINUS;
    if (name == "esc") return GLFW_KEY_ESCAPE;
    return 0;
}

// "size=WxH" as a resize; false when it is not one.
bool parse_size(const std::string& text, ScriptedInput& input) {
    unsigned w = 0, h = 0;
    char x = 0, end = 0;
    if (text.rfind("size=", 0) != 0) return false;
    std::istringstream in(text.substr(5));
    if (!(in >> w >> x >> h) || x != 'x' || (in >> end) || w < 1 || h < 1 || w > 8192 || h > 8192)
        return false;
    input.width = w, input.height = h;
    return true;
}

// "drag=DXxDY": a left drag by (DX, DY) window pixels, each within +-4096.
bool parse_drag(const std::string& text, ScriptedInput& input) {
    int dx = 0, dy = 0;
    char x = 0, end = 0;
    if (text.rfind("drag=", 0) != 0) return false;
    std::istringstream in(text.substr(5));
    if (!(in >> dx >> x >> dy) || x != 'x' || (in >> end) || std::abs(dx) > 4096 ||
        std::abs(dy) > 4096)
        return false;
    input.drag = glm::vec2(float(dx), float(dy));
    return true;
}

}  // namespace

void check_display() {
    if (!has_env("DISPLAY") && !has_env("WAYLAND_DISPLAY"))
        throw Error(
            "--preview needs a display, but neither DISPLAY nor WAYLAND_DISPLAY is set "
            "(render to a file with --out instead)");
}

Glfw::Glfw() {
    if (!glfwInit()) throw Error("--preview: cannot open the display (" + glfw_error() + ")");
    if (!glfwVulkanSupported()) {
        glfwTerminate();
        throw Error("--preview: GLFW finds no Vulkan loader for a window surface");
    }
}

Glfw::~Glfw() {
    glfwTerminate();
}

std::vector<std::string> Glfw::instance_extensions() const {
    uint32_t count = 0;
    const char** names = glfwGetRequiredInstanceExtensions(&count);
    if (!names)
        throw Error("--preview: Vulkan cannot present to this display (" + glfw_error() + ")");
    return {names, names + count};
}

Window::Window(uint32_t width, uint32_t height, const std::string& title) {
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    m_window = glfwCreateWindow(int(width), int(height), title.c_str(), nullptr, nullptr);
    if (!m_window) throw Error("--preview: cannot create a window (" + glfw_error() + ")");
    glfwSetWindowUserPointer(m_window, this);
    glfwSetKeyCallback(m_window, &Window::on_key);
    glfwSetCursorPosCallback(m_window, &Window::on_cursor);
    glfwSetScrollCallback(m_window, &Window::on_scroll);
    glfwGetCursorPos(m_window, &m_cursor.x, &m_cursor.y);
}

Window::~Window() {
    glfwDestroyWindow(m_window);
}

vk::raii::SurfaceKHR Window::create_surface(const vk::raii::Instance& instance) const {
    VkSurfaceKHR surface = VK_NULL_HANDLE;
    VkResult result = glfwCreateWindowSurface(*instance, m_window, nullptr, &surface);
    if (result != VK_SUCCESS)
        throw Error("--preview: cannot create a Vulkan surface for the window (" +
                    vk::to_string(vk::Result(result)) + ")");
    return vk::raii::SurfaceKHR(instance, surface);
}

vk::Extent2D Window::framebuffer_size() const {
    int w = 0, h = 0;
    glfwGetFramebufferSize(m_window, &w, &h);
    return {uint32_t(std::max(w, 0)), uint32_t(std::max(h, 0))};
}

bool Window::should_close() const {
    return glfwWindowShouldClose(m_window);
}

bool Window::key_down(int key) const {
    return glfwGetKey(m_window, key) == GLFW_PRESS;
}

void Window::set_title(const std::string& title) {
    glfwSetWindowTitle(m_window, title.c_str());
}

void Window::set_size(uint32_t width, uint32_t height) {
    glfwSetWindowSize(m_window, int(width), int(height));
}

Input Window::take_input() {
    Input input = std::move(m_input);
    m_input = Input{};
    return input;
}

void Window::on_key(GLFWwindow* window, int key, int, int action, int) {
    if (action == GLFW_PRESS || action == GLFW_REPEAT) owner(window).m_input.pressed.push_back(key);
}

void Window::on_cursor(GLFWwindow* window, double x, double y) {
    Window& self = owner(window);
    glm::dvec2 cursor(x, y);
    if (glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS)
        self.m_input.drag += glm::vec2(cursor - self.m_cursor);
    self.m_cursor = cursor;
}

void Window::on_scroll(GLFWwindow* window, double, double y) {
    owner(window).m_input.wheel += float(y);
}

std::vector<ScriptedInput> parse_preview_keys(const std::string& spec) {
    std::vector<ScriptedInput> script;
    std::istringstream items(spec);
    for (std::string item; std::getline(items, item, ',');) {
        ScriptedInput input;
        size_t colon = item.find(':');
        std::string frame = item.substr(0, colon),
                    key = colon == std::string::npos ? "" : item.substr(colon + 1);
        bool frame_ok = !frame.empty() && frame.size() < 9 &&
                        frame.find_first_not_of("0123456789") == std::string::npos;
        if (frame_ok) input.frame = uint32_t(std::stoul(frame));
        input.key = key_code(key);
        input.capture = key == "capture";
        bool event =
            input.key != 0 || input.capture || parse_size(key, input) || parse_drag(key, input);
        if (!frame_ok || !event)
            throw Error("--preview-keys: '" + item +
                        "' is not FRAME:KEY (KEY a letter, a digit, plus, minus, esc, size=WxH, "
                        "drag=DXxDY or capture)");
        script.push_back(input);
    }
    return script;
}

}  // namespace vkskel

namespace vkskel {

void poll_events(double seconds) {
    if (seconds > 0)
        glfwWaitEventsTimeout(seconds);
    else
        glfwPollEvents();
}

}  // namespace vkskel
