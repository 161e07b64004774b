// An RGBA8 OpenGL texture filled from host memory (GlTexture.hpp).
#include "GlTexture.hpp"

#include <GL/gl.h>

namespace semshade::studio {

GlTexture::~GlTexture() {
    release();
}

void GlTexture::release() {
    if (id_) glDeleteTextures(1, &id_);
    id_ = 0;
    width_ = height_ = 0;
}

void GlTexture::upload(int width, int height, const uint8_t* rgba) {
    if (width <= 0 || height <= 0 || !rgba) return;
    if (!id_) {
        glGenTextures(1, &id_);
        glBindTexture(GL_TEXTURE_2D, id_);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    }
    glBindTexture(GL_TEXTURE_2D, id_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    if (width != width_ || height != height_) {
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
        width_ = width;
        height_ = height;
    } else {
        glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
    }
}

std::vector<float> readBackBuffer(int width, int height) {
    std::vector<uint8_t> raw(size_t(width) * size_t(height) * 3);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_BACK);
    glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, raw.data());
    std::vector<float> out(raw.size());
    for (int y = 0; y < height; ++y) // GL rows start at the bottom
        for (size_t i = 0; i < size_t(width) * 3; ++i)
            out[size_t(y) * size_t(width) * 3 + i] =
                float(raw[size_t(height - 1 - y) * size_t(width) * 3 + i]) / 255.0f;
    return out;
}

} // namespace semshade::studio
