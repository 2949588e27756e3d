#include "atelier/core/pass_images.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>

#include <nlohmann/json.hpp>

namespace atelier {

namespace {

std::string hexColour(const std::array<std::uint8_t, 3>& c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
  return buf;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// Row y of the output (top first) is row height - 1 - y of GL's buffers.
std::size_t glIndex(const PassBuffers& b, int x, int y) {
  return (static_cast<std::size_t>(b.height - 1 - y) * b.width + x) * 4;
}

PassImage blank(RenderPass pass, const PassBuffers& b, int channels, int bitDepth) {
  PassImage p;
  p.pass = pass;
  p.width = b.width;
  p.height = b.height;
  p.channels = channels;
  p.bitDepth = bitDepth;
  p.data.assign(static_cast<std::size_t>(b.width) * b.height * channels * (bitDepth / 8), 0);
  p.text.emplace_back("Software", "Atelier");
  p.text.emplace_back("atelier:pass", passName(pass));
  return p;
}

PassImage depthPass(const PassBuffers& b) {
  PassImage p = blank(kPassDepth, b, 1, 16);
  for (int y = 0; y < b.height; ++y) {
    std::uint8_t* out = &p.data[static_cast<std::size_t>(y) * b.width * 2];
    const std::uint8_t* in = &b.depthIds[glIndex(b, 0, y)];
    for (int x = 0; x < b.width; ++x, in += 4, out += 2) out[0] = in[0], out[1] = in[1];
  }
  p.text.emplace_back("atelier:near", number(b.nearPlane));
  p.text.emplace_back("atelier:far", number(b.farPlane));
  p.text.emplace_back("atelier:encoding",
                      "view depth (along the view axis) in model units: d = near + (v - 1) / "
                      "65534 * (far - near); v = 0 where no surface");
  return p;
}

PassImage normalPass(const PassBuffers& b) {
  PassImage p = blank(kPassNormal, b, 3, 8);
  for (int y = 0; y < b.height; ++y) {
    std::uint8_t* out = &p.data[static_cast<std::size_t>(y) * b.width * 3];
    const std::uint8_t* in = &b.normalCover[glIndex(b, 0, y)];
    // aov.frag's clear leaves black where no surface: a plain copy, no test a pixel.
    for (int x = 0; x < b.width; ++x, in += 4, out += 3)
      out[0] = in[0], out[1] = in[1], out[2] = in[2];
  }
  p.text.emplace_back("atelier:encoding",
                      "view-space normal (+x right, +y up, +z towards the camera) as "
                      "(n * 0.5 + 0.5) * 255; black where no surface");
  return p;
}

PassImage maskPass(const PassBuffers& b) {
  PassImage p = blank(kPassMask, b, 1, 8);
  for (int y = 0; y < b.height; ++y) {
    std::uint8_t* out = &p.data[static_cast<std::size_t>(y) * b.width];
    const std::uint8_t* in = &b.beautyCover[glIndex(b, 0, y)];
    for (int x = 0; x < b.width; ++x, in += 4) out[x] = in[3];
  }
  p.text.emplace_back("atelier:encoding", "coverage of the beauty image, 0-255");
  return p;
}

// An id map: channel 0 (objects) or 1 (materials) of the ids as palette indices (the value is
// the index, its colour the palette's entry), with `legend` (value -> what it stands for) in
// the text. One byte a pixel: a third of an RGB map's to assemble and to deflate.
PassImage idPass(RenderPass pass, const PassBuffers& b, int channel,
                 const std::map<int, nlohmann::json>& legend) {
  PassImage p = blank(pass, b, 1, 8);
  static const std::vector<std::array<std::uint8_t, 3>> palette = [] {  // made once
    std::vector<std::array<std::uint8_t, 3>> colours(256);
    for (int v = 0; v < 256; ++v) colours[static_cast<std::size_t>(v)] = idColour(v);
    return colours;
  }();
  p.palette = palette;
  for (int y = 0; y < b.height; ++y) {
    std::uint8_t* out = &p.data[static_cast<std::size_t>(y) * b.width];
    const std::uint8_t* in = &b.depthIds[glIndex(b, 0, y)] + 2 + channel;
    for (int x = 0; x < b.width; ++x, in += 4) out[x] = *in;  // 0 where no surface: black
  }
  nlohmann::json entries = nlohmann::json::array();
  for (const auto& [value, what] : legend) {
    nlohmann::json e = what;
    e["value"] = value;
    e["colour"] = hexColour(idColour(value));
    entries.push_back(std::move(e));
  }
  p.text.emplace_back("atelier:legend",
                      entries.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  return p;
}

}  // namespace

std::array<std::uint8_t, 3> idColour(int v) {
  if (v <= 0) return {0, 0, 0};
  // Hues a golden angle apart, two saturation and value steps: neighbours never look alike.
  const double h = std::fmod(v * 0.6180339887498949, 1.0) * 6.0;
  const double s = v % 2 ? 0.75 : 0.55, val = v % 3 ? 0.95 : 0.75;
  const int sector = static_cast<int>(h);
  const double f = h - sector, pv = val * (1 - s), q = val * (1 - s * f),
               t = val * (1 - s * (1 - f));
  double r = val, g = t, bl = pv;
  switch (sector % 6) {
    case 1: r = q, g = val, bl = pv; break;
    case 2: r = pv, g = val, bl = t; break;
    case 3: r = pv, g = q, bl = val; break;
    case 4: r = t, g = pv, bl = val; break;
    case 5: r = val, g = pv, bl = q; break;
    default: break;
  }
  return {static_cast<std::uint8_t>(std::lround(r * 255)),
          static_cast<std::uint8_t>(std::lround(g * 255)),
          static_cast<std::uint8_t>(std::lround(bl * 255))};
}

std::vector<PassImage> assemblePasses(unsigned mask, const PassBuffers& b, const Scene& scene) {
  std::vector<PassImage> out;
  for (const RenderPass pass : passesOf(mask)) {
    switch (pass) {
      case kPassDepth: out.push_back(depthPass(b)); break;
      case kPassNormal: out.push_back(normalPass(b)); break;
      case kPassMask: out.push_back(maskPass(b)); break;
      case kPassId: {
        // The value gpu_scene.cpp gives instance i: i % 255 + 1 (more than 255 share values).
        std::map<int, nlohmann::json> legend;
        for (std::size_t i = 0; i < scene.instances.size(); ++i) {
          nlohmann::json& e = legend[static_cast<int>(i % 255) + 1];
          const int mesh = scene.instances[i].mesh;
          e["instances"].push_back(i);
          e["meshes"].push_back(mesh);
        }
        out.push_back(idPass(kPassId, b, 0, legend));
        break;
      }
      case kPassMaterial: {
        std::map<int, nlohmann::json> legend;
        for (std::size_t m = 0; m < scene.materials.size(); ++m)
          legend[static_cast<int>(m % 255) + 1]["materials"].push_back(
              {{"index", m}, {"name", scene.materials[m].name}});
        out.push_back(idPass(kPassMaterial, b, 1, legend));
        break;
      }
    }
  }
  return out;
}

}  // namespace atelier
