#include "host/gltf_numbers.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <span>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "host/error.h"

namespace vkskel::gltf {
namespace {

// What an integer property may hold, and how messages write it.
struct Range {
    double min, max;
    const char* text;
};
constexpr Range kReference{0, 2147483647.0, "[0, 2147483647]"};  // indices, enums: tinygltf's int
// Offsets, lengths, counts: tinygltf's size_t (their products are bounds-checked later).
constexpr Range kSize{0, 18446744073709551615.0, "[0, 2^64 - 1]"};
constexpr Range kByteLength{1, 18446744073709551615.0, "[1, 2^64 - 1]"};
constexpr Range kStride{4, 252, "[4, 252]"};  // and a multiple of 4, which tinygltf checks
// What tinygltf keeps of an integer inside an extension object.
constexpr Range kExtensionInteger{-2147483648.0, 2147483647.0, "[-2^31, 2^31 - 1]"};

// A path pattern: object keys, "#" for any array element, "*" for any object key.
struct Rule {
    std::vector<std::string_view> pattern;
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

// The properties that the glTF schema requires, by the path of the object that holds them.
struct Required {
    std::vector<std::string_view> pattern;
    std::vector<std::string_view> keys;
};

const std::vector<Required>& required_properties() {
    static const std::vector<Required> all = {
        {{}, {"asset"}},
        {{"asset"}, {"version"}},
        {{"meshes", "#"}, {"primitives"}},
        {{"meshes", "#", "primitives", "#"}, {"attributes"}},
        {{"accessors", "#"}, {"componentType", "count", "type"}},
        {{"accessors", "#", "sparse"}, {"count", "indices", "values"}},
        {{"accessors", "#", "sparse", "indices"}, {"bufferView", "componentType"}},
        {{"accessors", "#", "sparse", "values"}, {"bufferView"}},
        {{"bufferViews", "#"}, {"buffer", "byteLength"}},
        {{"buffers", "#"}, {"byteLength"}},
        {{"cameras", "#"}, {"type"}},
        {{"cameras", "#", "perspective"}, {"yfov", "znear"}},
        {{"cameras", "#", "orthographic"}, {"xmag", "ymag", "zfar", "znear"}},
        {{"skins", "#"}, {"joints"}},
        {{"animations", "#"}, {"channels", "samplers"}},
        {{"animations", "#", "channels", "#"}, {"sampler", "target"}},
        {{"animations", "#", "channels", "#", "target"}, {"path"}},
        {{"animations", "#", "samplers", "#"}, {"input", "output"}},
        {{"extensions", "KHR_lights_punctual", "lights", "#"}, {"type"}},
    };
    return all;
}

// One step of the path to the current value: an object key, or an array element.
struct Step {
    bool element = false;
    std::string key;
    size_t index = 0;               // of an element; it moves on as the array's values come
    std::vector<std::string> keys;  // of an object: the keys seen so far
    std::string type;               // of an object: its "type", when that is a string
};

bool matches(std::string_view pattern, const Step& step) {
    return pattern == "#" ? step.element : !step.element && (pattern == "*" || pattern == step.key);
}

bool inside(std::span<const Step> path, std::string_view key) {
    return std::any_of(path.begin(), path.end(),
                       [&](const Step& step) { return !step.element && step.key == key; });
}

// The range that the property at `path` must be an integer in, or null when it is free.
const Range* range_at(const std::vector<Step>& path) {
    for (const Rule& rule : rules()) {
        if (rule.pattern.size() == path.size() &&
            std::equal(rule.pattern.begin(), rule.pattern.end(), path.begin(), matches))
            return &rule.range;
    }
    // A textureInfo of a material or of its extensions: "...Texture": {"index", "texCoord"}
    // (not inside extras, which are the application's).
    if (path.size() >= 4 && path[0].key == "materials" && !inside(path, "extras") &&
        path[path.size() - 2].key.ends_with("Texture") &&
        (path.back().key == "index" || path.back().key == "texCoord"))
        return &kReference;
    // Any other integer in an extension object, which tinygltf keeps as int.
    if (inside(path, "extensions") && !inside(path, "extras")) return &kExtensionInteger;
    return nullptr;
}

// "nodes[3].mesh": the first `length` steps of the path (all by default).
std::string path_text(const std::vector<Step>& path, size_t length = std::string::npos) {
    std::string text;
    for (size_t i = 0; i < std::min(length, path.size()); ++i) {
        const Step& step = path[i];
        if (step.element)
            text += "[" + std::to_string(step.index) + "]";
        else
            text += (text.empty() ? "" : ".") + step.key;
    }
    return text;
}

// The properties that the object closing now (the last step of `path`) must hold: the
// schema's, an index in a material's textureInfo, and a camera's object of its type.
std::vector<std::string_view> required_at(const std::vector<Step>& path) {
    const std::span<const Step> object(path.data(), path.size() - 1);
    std::vector<std::string_view> keys;
    for (const Required& rule : required_properties()) {
        if (rule.pattern.size() == object.size() &&
            std::equal(rule.pattern.begin(), rule.pattern.end(), object.begin(), matches))
            keys.insert(keys.end(), rule.keys.begin(), rule.keys.end());
    }
    if (object.size() >= 2 && object[0].key == "materials" && !inside(object, "extras") &&
        object.back().key.ends_with("Texture"))
        keys.push_back("index");
    const std::string& type = path.back().type;
    if (object.size() == 2 && object[0].key == "cameras" &&
        (type == "perspective" || type == "orthographic"))
        keys.push_back(type);
    return keys;
}

// Follows the path through the document's events and checks each value that a rule names, and
// each object closing for the properties it must hold.
// Other values in extension objects are free; only their integers must fit 32 bits.
class PropertyChecker : public nlohmann::json_sax<nlohmann::json> {
public:
    bool null() override { return not_a_number("null"); }
    bool boolean(bool) override { return not_a_number("a boolean"); }
    bool number_integer(number_integer_t v) override {
        return number(double(v), std::to_string(v));
    }
    bool number_unsigned(number_unsigned_t v) override {
        return number(double(v), std::to_string(v));
    }
    // tinygltf drops integers written as 0.0 or 1e2, so they are refused too.
    bool number_float(number_float_t, const string_t& text) override {
        return not_a_number(text.c_str());
    }
    bool string(string_t& value) override {
        if (!m_path.empty() && !m_path.back().element && m_path.back().key == "type")
            m_path.back().type = value;
        return not_a_number("a string");
    }
    bool binary(binary_t&) override { return not_a_number("binary"); }
    bool start_object(std::size_t) override {
        not_a_number("an object");
        m_path.push_back({});
        return true;
    }
    bool key(string_t& k) override {
        m_path.back().key = k;
        m_path.back().keys.push_back(k);
        return true;
    }
    bool end_object() override {
        check_required();
        return close();
    }
    bool start_array(std::size_t) override {
        not_a_number("an array");
        // The first value moves the index on to 0.
        Step element;
        element.element = true;
        element.index = std::numeric_limits<size_t>::max();
        m_path.push_back(element);
        return true;
    }
    bool end_array() override { return close(); }
    bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
        return false;  // tinygltf reports malformed JSON in its own words
    }

private:
    void next_value() {
        if (!m_path.empty() && m_path.back().element) ++m_path.back().index;
    }
    bool number(double v, const std::string& text) {
        next_value();
        const Range* range = range_at(m_path);
        if (range == &kExtensionInteger && !(v >= range->min && v <= range->max))
            throw Error(path_text(m_path) + " is the integer " + text +
                        ", beyond the 32 bits kept in extensions (write it as " + text + ".0)");
        if (range && !(v >= range->min && v <= range->max))
            throw Error(path_text(m_path) + " is " + text + ", not an integer in " + range->text);
        return true;
    }
    bool not_a_number(const char* what) {
        next_value();
        const Range* range = range_at(m_path);
        if (range && range != &kExtensionInteger)
            throw Error(path_text(m_path) + " is " + what + ", not an integer");
        return true;
    }
    bool close() {
        m_path.pop_back();
        return true;
    }
    // tinygltf's own messages for these name no element, and some the wrong one.
    void check_required() const {
        const std::vector<std::string>& seen = m_path.back().keys;
        for (std::string_view key : required_at(m_path)) {
            if (std::find(seen.begin(), seen.end(), key) != seen.end()) continue;
            const std::string object = path_text(m_path, m_path.size() - 1);
            throw Error((object.empty() ? "the file" : object) + " has no \"" + std::string(key) +
                        "\", which glTF requires");
        }
    }

    std::vector<Step> m_path;
};

}  // namespace

void check_properties(const char* json, size_t size) {
    PropertyChecker checker;
    nlohmann::json::sax_parse(json, json + size, &checker, nlohmann::json::input_format_t::json,
                              false);
}

std::string number_text(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", value);
    return text;
}

float finite_float(double value, const std::string& what) {
    if (!std::isfinite(value)) throw Error(what + " is not a finite number");
    if (std::abs(value) > double(std::numeric_limits<float>::max()))
        throw Error(what + " " + number_text(value) + " is beyond the 32-bit float range");
    return float(value);
}

}  // namespace vkskel::gltf
