#include "host/output_exr.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>

#include <array>
#include <charconv>
#include <exception>

#include "host/atomic_file.h"
#include "host/error.h"

namespace vkskel {
namespace {

// One EXR layer: where its values live in an Image and what its channels are called.
struct Layer {
    std::vector<float> Image::*data;
    int components;
    std::array<const char*, 3> channels;
};

constexpr std::array<Layer, 6> kLayers = {{
    {&Image::rgb, 3, {"R", "G", "B"}},
    {&Image::albedo, 3, {"albedo.R", "albedo.G", "albedo.B"}},
    {&Image::normal, 3, {"normal.X", "normal.Y", "normal.Z"}},
    {&Image::depth, 1, {"depth.Z", nullptr, nullptr}},
    {&Image::variance, 3, {"variance.R", "variance.G", "variance.B"}},
    {&Image::skeleton, 3, {"skeleton.R", "skeleton.G", "skeleton.B"}},
}};

// A pixel count beyond which read_exr refuses a file instead of allocating for it.
constexpr uint64_t kMaxReadPixels = uint64_t(1) << 28;

// Library messages can span lines; vkskel's errors are one line.
std::string one_line(std::string text) {
    for (char& c : text)
        if (c == '\n' || c == '\r') c = ' ';
    return text;
}

// Throws unless every layer is empty or holds exactly components values per pixel.
void check_image(const std::string& path, const Image& image) {
    if (image.width == 0 || image.height == 0)
        throw Error("cannot write '" + path + "': the image is empty");
    size_t pixels = size_t(image.width) * image.height;
    for (const Layer& layer : kLayers) {
        size_t size = (image.*layer.data).size();
        bool required = layer.data == &Image::rgb;
        if ((size != 0 || required) && size != pixels * layer.components)
            throw Error("cannot write '" + path + "': layer " + layer.channels[0] + " has " +
                        std::to_string(size) + " values, expected " +
                        std::to_string(pixels * layer.components));
    }
}

// The header: size, float channels of the layers present, ZIP compression, vkskel.* attributes.
Imf::Header make_header(const Image& image, const ImageMetadata& meta) {
    Imf::Header header(int(image.width), int(image.height));
    header.compression() = Imf::ZIP_COMPRESSION;
    for (const Layer& layer : kLayers) {
        if ((image.*layer.data).empty()) continue;
        for (int c = 0; c < layer.components; ++c)
            header.channels().insert(layer.channels[c], Imf::Channel(Imf::FLOAT));
    }
    header.insert("vkskel.spp", Imf::IntAttribute(int(meta.spp)));
    header.insert("vkskel.seed", Imf::StringAttribute(std::to_string(meta.seed)));
    header.insert("vkskel.version", Imf::StringAttribute(meta.version));
    header.insert("vkskel.scene", Imf::StringAttribute(meta.scene));
    header.insert("vkskel.sampling", Imf::StringAttribute(meta.sampling));
    return header;
}

// Slices of one interleaved layer whose pixel (0, 0) sits at the data window's origin.
void add_slices(Imf::FrameBuffer& frame, const Layer& layer, const float* data,
                const Imath::Box2i& window) {
    size_t x_stride = sizeof(float) * layer.components;
    size_t y_stride = x_stride * size_t(window.max.x - window.min.x + 1);
    for (int c = 0; c < layer.components; ++c)
        frame.insert(layer.channels[c],
                     Imf::Slice::Make(Imf::FLOAT, data + c, window, x_stride, y_stride));
}

// The vkskel.* attributes of a header, where present.
ImageMetadata read_metadata(const Imf::Header& header) {
    ImageMetadata meta;
    if (auto* spp = header.findTypedAttribute<Imf::IntAttribute>("vkskel.spp"))
        meta.spp = uint32_t(spp->value());
    if (auto* seed = header.findTypedAttribute<Imf::StringAttribute>("vkskel.seed")) {
        const std::string& s = seed->value();
        std::from_chars(s.data(), s.data() + s.size(), meta.seed);
    }
    auto text = [&](const char* name, std::string& field) {
        if (auto* a = header.findTypedAttribute<Imf::StringAttribute>(name)) field = a->value();
    };
    text("vkskel.version", meta.version);
    text("vkskel.scene", meta.scene);
    text("vkskel.sampling", meta.sampling);
    return meta;
}

// Whether the file has any channel of the layer (missing ones are read as 0).
bool has_layer(const Imf::ChannelList& channels, const Layer& layer) {
    for (int c = 0; c < layer.components; ++c)
        if (channels.findChannel(layer.channels[c])) return true;
    return false;
}

// Reads the pixels of an opened file into an Image.
Image read_pixels(const std::string& path, Imf::InputFile& file) {
    const Imath::Box2i window = file.header().dataWindow();
    int64_t width = int64_t(window.max.x) - window.min.x + 1;
    int64_t height = int64_t(window.max.y) - window.min.y + 1;
    if (width <= 0 || height <= 0 || uint64_t(width) * uint64_t(height) > kMaxReadPixels)
        throw Error("cannot read '" + path + "': unsupported image size " + std::to_string(width) +
                    "x" + std::to_string(height));
    const Imf::ChannelList& channels = file.header().channels();
    for (const char* name : kLayers[0].channels)
        if (!channels.findChannel(name))
            throw Error("cannot read '" + path + "': no channel " + name);
    Image image;
    image.width = uint32_t(width);
    image.height = uint32_t(height);
    size_t pixels = size_t(width) * size_t(height);
    Imf::FrameBuffer frame;
    for (const Layer& layer : kLayers) {
        if (!has_layer(channels, layer)) continue;
        std::vector<float>& data = image.*layer.data;
        data.assign(pixels * layer.components, 0.0f);
        add_slices(frame, layer, data.data(), window);
    }
    file.setFrameBuffer(frame);
    file.readPixels(window.min.y, window.max.y);
    return image;
}

}  // namespace

void write_exr(const std::string& path, const Image& image, const ImageMetadata& meta) {
    check_image(path, image);
    const Imf::Header header = make_header(image, meta);
    const Imath::Box2i window = header.dataWindow();
    write_file_atomically(path, [&](const std::string& temp) {
        // OpenEXR throws Iex exceptions; they become one-line vkskel errors.
        try {
            Imf::OutputFile file(temp.c_str(), header);
            Imf::FrameBuffer frame;
            for (const Layer& layer : kLayers)
                if (!(image.*layer.data).empty())
                    add_slices(frame, layer, (image.*layer.data).data(), window);
            file.setFrameBuffer(frame);
            file.writePixels(int(image.height));
        } catch (const std::exception& e) {
            throw Error("cannot write '" + path + "': " + one_line(e.what()));
        }
    });
}

Image read_exr(const std::string& path, ImageMetadata* meta) {
    try {
        Imf::InputFile file(path.c_str());
        Image image = read_pixels(path, file);
        if (meta) *meta = read_metadata(file.header());
        return image;
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        throw Error("cannot read '" + path + "': " + one_line(e.what()));
    }
}

}  // namespace vkskel
