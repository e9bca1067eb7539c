// Mip pyramids of float RGBA textures.
//
// Level 0 is the image; level l+1 has width max(1, floor(w_l / 2)) and height
// max(1, floor(h_l / 2)) (the OpenGL/D3D rounding), down to 1 x 1, so any size, power
// of two or not, works. Each level is filtered from the one above it, separably (x
// then y), with the box filter of the new texel's footprint:
//   * even size: the 2-tap box (1/2, 1/2);
//   * odd size n = 2m + 1: the 3-tap polyphase box of "Non-Power-of-Two Mipmapping"
//     (NVIDIA, 2005), as in pbrt: output texel i takes input texels 2i, 2i+1, 2i+2 with
//     weights ((m - i) / n, m / n, (i + 1) / n);
//   * size 1: copied.
// Why a box: the sampler reconstructs with a (bi/tri)linear tent, so a box per level
// gives the classic trilinear pyramid; every input texel receives the same total
// weight in both cases, so each level's mean equals the base mean exactly (up to
// float rounding; tested), no level rings (no negative lobes, unlike Lanczos), and a
// constant image stays constant. Its cost is a little extra blur compared with a
// Lanczos/Kaiser kernel, which is what the trilinear lookup adds anyway.
//
// Filtering happens in linear space: an sRGB colour map (TextureEncoding::kSrgb, an
// integer-encoded image) has its RGB decoded with the exact sRGB curve when the
// pyramid is built, so the sampler never decodes. Alpha is always linear and is not
// premultiplied. Texels are stored as float RGBA (16 bytes; 4/3 of that for the whole
// pyramid): exact, and the sampler needs no conversion.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "texture/image_rgba.h"

namespace coray {

// How the values of an integer-encoded image (PNG, JPEG) are to be interpreted.
// Linear images (EXR, HDR) are always used as they are.
enum class TextureEncoding : int32_t {
  kSrgb = 0,    // colour map: RGB decoded from sRGB before filtering
  kLinear = 1,  // data map (normals, roughness, masks): values used as stored
};

// What a texture coordinate outside [0, 1) does, per axis.
enum class WrapMode : int32_t {
  kRepeat = 0,  // the texture tiles
  kClamp = 1,   // the border texels extend
};

// The exact sRGB decoding curve (IEC 61966-2-1), for x in [0, 1].
float srgb_to_linear(float x);

// A read-only view of a pyramid for the sampling kernels (plain data, shared by every
// ISA). Texel (x, y) of level l is texels[4 * (texel_offset[l] + y * width[l] + x)].
// Borrowed: valid while the MipPyramid lives and is not modified.
struct MipView {
  const float* texels = nullptr;
  const int32_t* texel_offset = nullptr;
  const int32_t* width = nullptr;
  const int32_t* height = nullptr;
  int32_t level_count = 0;
};

class MipPyramid {
 public:
  MipPyramid() = default;

  // Builds every level from an image (see the file comment for the filter and the
  // encoding). Throws std::invalid_argument for an empty or inconsistent image.
  static MipPyramid build(const ImageRGBA& image, TextureEncoding encoding);
  // Builds from linear float RGBA, rows packed, row 0 at the top.
  static MipPyramid build_linear(int width, int height, const float* rgba);
  // Takes levels as given (for tests and precomputed pyramids): each level must have
  // the size rule above applied to the one before, down to 1 x 1. Throws
  // std::invalid_argument otherwise.
  static MipPyramid from_levels(const std::vector<ImageRGBA>& levels);

  int level_count() const { return int(width_.size()); }
  int width(int level = 0) const { return width_[level]; }
  int height(int level = 0) const { return height_[level]; }
  // The RGBA texels of a level, rows packed.
  const float* level_texels(int level) const { return texels_.data() + std::size_t(offset_[level]) * 4; }
  // Memory held by the texels, in bytes.
  std::size_t bytes() const { return texels_.size() * sizeof(float); }

  MipView view() const {
    return MipView{texels_.data(), offset_.data(), width_.data(), height_.data(), int32_t(width_.size())};
  }

  // One down-sampling step (the filter above) from w x h RGBA to its next level.
  static void downsample(const float* src, int w, int h, float* dst);
  // The size of the next level along one axis.
  static int next_size(int n) { return n > 1 ? n / 2 : 1; }

 private:
  std::vector<float> texels_;    // all levels, level 0 first
  std::vector<int32_t> offset_;  // first texel of each level
  std::vector<int32_t> width_;
  std::vector<int32_t> height_;
};

}  // namespace coray
