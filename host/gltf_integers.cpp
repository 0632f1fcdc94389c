#include "host/gltf_integers.h"

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "host/error.h"

namespace vkskel::gltf {
namespace {

// What an integer property may hold.
struct Range {
    double min, max;
};
constexpr Range kReference{0, 2147483647.0};  // indices, enums: tinygltf's int
// Offsets, lengths, counts: tinygltf's size_t (their products are bounds-checked later).
constexpr Range kSize{0, 18446744073709551615.0};
constexpr Range kByteLength{1, 18446744073709551615.0};
constexpr Range kStride{4, 252};  // and a multiple of 4, which tinygltf checks

// A path pattern: object keys, "#" for any array element, "*" for any object key.
struct Rule {
    std::vector<const char*> pattern;
    Range range;
};

const std::vector<Rule>& rules() {
    static const std::vector<Rule> all = {
        {{"scene"}, kReference},
        {{"scenes", "#", "nodes", "#"}, kReference},
        {{"nodes", "#", "camera"}, kReference},
        {{"nodes", "#", "mesh"}, kReference},
        {{"nodes", "#", "skin"}, kReference},
        {{"nodes", "#", "children", "#"}, kReference},
        {{"nodes", "#", "extensions", "KHR_lights_punctual", "light"}, kReference},
        {{"meshes", "#", "primitives", "#", "indices"}, kReference},
        {{"meshes", "#", "primitives", "#", "material"}, kReference},
        {{"meshes", "#", "primitives", "#", "mode"}, kReference},
        {{"meshes", "#", "primitives", "#", "attributes", "*"}, kReference},
        {{"meshes", "#", "primitives", "#", "targets", "#", "*"}, kReference},
        {{"accessors", "#", "bufferView"}, kReference},
        {{"accessors", "#", "byteOffset"}, kSize},
        {{"accessors", "#", "componentType"}, kReference},
        {{"accessors", "#", "count"}, kSize},
        {{"accessors", "#", "sparse", "count"}, kSize},
        {{"accessors", "#", "sparse", "indices", "bufferView"}, kReference},
        {{"accessors", "#", "sparse", "indices", "byteOffset"}, kSize},
        {{"accessors", "#", "sparse", "indices", "componentType"}, kReference},
        {{"accessors", "#", "sparse", "values", "bufferView"}, kReference},
        {{"accessors", "#", "sparse", "values", "byteOffset"}, kSize},
        {{"bufferViews", "#", "buffer"}, kReference},
        {{"bufferViews", "#", "byteOffset"}, kSize},
        {{"bufferViews", "#", "byteLength"}, kSize},
        {{"bufferViews", "#", "byteStride"}, kStride},
        {{"bufferViews", "#", "target"}, kReference},
        {{"buffers", "#", "byteLength"}, kByteLength},
        {{"images", "#", "bufferView"}, kReference},
        {{"textures", "#", "sampler"}, kReference},
        {{"textures", "#", "source"}, kReference},
        {{"samplers", "#", "magFilter"}, kReference},
        {{"samplers", "#", "minFilter"}, kReference},
        {{"samplers", "#", "wrapS"}, kReference},
        {{"samplers", "#", "wrapT"}, kReference},
        {{"skins", "#", "inverseBindMatrices"}, kReference},
        {{"skins", "#", "skeleton"}, kReference},
        {{"skins", "#", "joints", "#"}, kReference},
        {{"animations", "#", "channels", "#", "sampler"}, kReference},
        {{"animations", "#", "channels", "#", "target", "node"}, kReference},
        {{"animations", "#", "samplers", "#", "input"}, kReference},
        {{"animations", "#", "samplers", "#", "output"}, kReference},
    };
    return all;
}

// One step of the path to the current value: an object key, or an array index.
struct Step {
    std::string key;  // empty for an array element
    size_t index = 0;
};

bool ends_with(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() &&
           s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The range that the property at `path` must be an integer in, or null when it is free.
const Range* range_at(const std::vector<Step>& path) {
    for (const Rule& rule : rules()) {
        if (rule.pattern.size() != path.size()) continue;
        bool match = true;
        for (size_t i = 0; i < path.size() && match; ++i) {
            const std::string p = rule.pattern[i];
            match = p == "#"   ? path[i].key.empty()
                    : p == "*" ? !path[i].key.empty()
                               : p == path[i].key;
        }
        if (match) return &rule.range;
    }
    // A textureInfo of a material or of its extensions: "...Texture": {"index", "texCoord"}
    // (not inside extras, which are the application's).
    const bool in_extras = std::any_of(path.begin(), path.end(),
                                       [](const Step& step) { return step.key == "extras"; });
    if (path.size() >= 4 && path[0].key == "materials" && !in_extras &&
        ends_with(path[path.size() - 2].key, "Texture") &&
        (path.back().key == "index" || path.back().key == "texCoord"))
        return &kReference;
    return nullptr;
}

// "nodes[3].mesh"
std::string path_text(const std::vector<Step>& path) {
    std::string text;
    for (const Step& step : path) {
        if (step.key.empty())
            text += "[" + std::to_string(step.index) + "]";
        else
            text += (text.empty() ? "" : ".") + step.key;
    }
    return text;
}

// Follows the path through the document's events and checks each value that a rule names.
class IntegerChecker : public nlohmann::json_sax<nlohmann::json> {
public:
    bool null() override { return not_a_number("null"); }
    bool boolean(bool) override { return not_a_number("a boolean"); }
    bool number_integer(number_integer_t v) override { return number(double(v)); }
    bool number_unsigned(number_unsigned_t v) override { return number(double(v)); }
    // tinygltf drops integers written as 0.0 or 1e2, so they are refused too.
    bool number_float(number_float_t, const string_t& text) override {
        return not_a_number(text.c_str());
    }
    bool string(string_t&) override { return not_a_number("a string"); }
    bool binary(binary_t&) override { return not_a_number("binary"); }
    bool start_object(std::size_t) override {
        not_a_number("an object");
        m_path.push_back({});
        m_in_object.push_back(true);
        return true;
    }
    bool key(string_t& k) override {
        m_path.back() = {k.empty() ? std::string(1, '\0') : k, 0};
        return true;
    }
    bool end_object() override { return close(); }
    bool start_array(std::size_t) override {
        not_a_number("an array");
        m_path.push_back({"", 0});
        m_in_object.push_back(false);
        m_first.push_back(true);
        return true;
    }
    bool end_array() override {
        m_first.pop_back();
        return close();
    }
    bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
        return false;  // tinygltf reports malformed JSON in its own words
    }

private:
    // Array elements are counted as they come: the path's last index moves on per value.
    void next_value() {
        if (!m_in_object.empty() && !m_in_object.back()) {
            if (m_first.back())
                m_first.back() = false;
            else
                ++m_path.back().index;
        }
    }
    bool number(double v) {
        next_value();
        const Range* range = range_at(m_path);
        if (range && !(v >= range->min && v <= range->max))
            throw Error(path_text(m_path) + " is " + number_text(v) + ", not an integer in [" +
                        number_text(range->min) + ", " + number_text(range->max) + "]");
        // tinygltf keeps the integers of extension objects as int: 2^32 would be read as 0.
        if (in_extension() && !(v >= -2147483648.0 && v <= 2147483647.0))
            throw Error(path_text(m_path) + " is the integer " + number_text(v) +
                        ", beyond the 32 bits kept in extensions (write it as " + number_text(v) +
                        ".0)");
        return true;
    }
    bool in_extension() const {
        bool inside = false;
        for (const Step& step : m_path) {
            if (step.key == "extras") return false;
            inside = inside || step.key == "extensions";
        }
        return inside;
    }
    bool not_a_number(const char* what) {
        next_value();
        if (range_at(m_path)) throw Error(path_text(m_path) + " is " + what + ", not an integer");
        return true;
    }
    bool close() {
        m_path.pop_back();
        m_in_object.pop_back();
        return true;
    }
    static std::string number_text(double v) {
        if (v >= 18446744073709551615.0) return "2^64 - 1";
        char text[32];
        std::snprintf(text, sizeof text, "%.17g", v);
        return text;
    }

    std::vector<Step> m_path;
    std::vector<bool> m_in_object;
    std::vector<bool> m_first;
};

}  // namespace

void check_integers(const char* json, size_t size) {
    IntegerChecker checker;
    nlohmann::json::sax_parse(json, json + size, &checker, nlohmann::json::input_format_t::json,
                              false);
}

}  // namespace vkskel::gltf
