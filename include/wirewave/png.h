#pragma once
// The one PNG writer of wirewave (libpng, fast settings: compression level 1, no filters), for
// figures and rendered frames alike. Pixels come as BGRA bytes (Cairo's ARGB32/RGB24 and the GL
// read-back on little-endian machines); alpha is dropped, the file is 8-bit RGB.
#include <cstdint>
#include <string>

namespace wirewave {

/// PNG bytes of a top-down BGRA image with `stride` bytes per row.
std::string encode_png(const std::uint8_t* bgra, int width, int height, int stride);

/// Write a top-down BGRA image as a PNG file; throws std::runtime_error if it cannot.
void write_png(const std::string& path, const std::uint8_t* bgra, int width, int height, int stride);

}  // namespace wirewave
