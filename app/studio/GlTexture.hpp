// An RGBA8 OpenGL texture filled from host memory. PoCL has no CL/GL sharing, so every frame
// travels OpenCL → host → GL; only GL 1.1 entry points are used (no loader needed).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace semshade::studio {

class GlTexture {
  public:
    GlTexture() = default;
    ~GlTexture();
    GlTexture(const GlTexture&) = delete;
    GlTexture& operator=(const GlTexture&) = delete;

    /// Uploads width × height RGBA8 pixels (top row first), reallocating on a size change.
    void upload(int width, int height, const uint8_t* rgba);
    void upload(int width, int height, const std::vector<uint8_t>& rgba) {
        upload(width, height, rgba.data());
    }

    /// Deletes the texture (call while the GL context is current).
    void release();

    bool valid() const { return id_ != 0 && width_ > 0; }
    unsigned id() const { return id_; }
    void* imguiId() const { return reinterpret_cast<void*>(static_cast<uintptr_t>(id_)); }
    int width() const { return width_; }
    int height() const { return height_; }

  private:
    unsigned id_ = 0;
    int width_ = 0, height_ = 0;
};

/// The window's back buffer as RGB floats in [0, 1], top row first (for --screenshot).
std::vector<float> readBackBuffer(int width, int height);

} // namespace semshade::studio
