// The image loader tinygltf calls for every image: before stb_image decodes (and allocates),
// the image's bufferView is checked against its buffer (tinygltf does not) and its size is read
// from the PNG or JPEG header and bounded (32768 per side, 2^27 texels).
#pragma once
#include <string>

#include <tiny_gltf.h>

namespace terrell::gltf {

// Same layout as tinygltf::LoadImageDataOption (declared only inside the library's
// implementation section): the default loader reads its user data as that struct.
struct StbImageOption {
    bool preserve_channels = false;
};

// The loader's user data, for one parse.
struct ImageContext {
    StbImageOption option;                   // preserve_channels: keep 1..4 channels
    const tinygltf::Model* model = nullptr;  // the model being parsed (its buffers come first)
    std::string error;                       // first failure, "images[i](name): reason"
};

// A tinygltf::LoadImageDataFunction; `user` is an ImageContext. On failure it returns false
// and the reason is in ImageContext::error.
bool loadImageChecked(tinygltf::Image* image, int index, std::string* err, std::string* warn,
                      int reqW, int reqH, const unsigned char* bytes, int size, void* user);

}  // namespace terrell::gltf
