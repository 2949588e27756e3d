#include "procedural_textures.hpp"

#include "atelier/core/procedural.hpp"

namespace atelier {

namespace {

void setSampling(GLenum target) {
  glTexParameteri(target, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(target, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(target, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(target, GL_TEXTURE_WRAP_T, GL_REPEAT);
  glGenerateMipmap(target);
}

gl::Texture upload(const GreyTexture& t) {
  gl::Texture tex = gl::makeTexture();
  glBindTexture(GL_TEXTURE_2D, tex.id());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, t.size, t.size, 0, GL_RED, GL_UNSIGNED_BYTE,
               t.texels.data());
  setSampling(GL_TEXTURE_2D);
  return tex;
}

}  // namespace

ProceduralSet makeProceduralSet(std::uint64_t seed) {
  ProceduralSet set;
  set.paper = upload(makePaper(seed));
  set.noiseLow = upload(makeNoise(seed, 512, 4, 3));
  set.noiseHigh = upload(makeNoise(seed + 1, 512, 64, 2));
  const std::vector<GreyTexture> tam = makeTonalArtMap(seed, 256, 6);
  const auto pack = [&](int first, int count) {
    const size_t n = tam[0].texels.size();
    std::vector<std::uint8_t> rgba(n * 4, 0);
    for (int c = 0; c < count; ++c)
      for (size_t i = 0; i < n; ++i) rgba[i * 4 + c] = tam[first + c].texels[i];
    gl::Texture tex = gl::makeTexture();
    glBindTexture(GL_TEXTURE_2D, tex.id());
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, tam[0].size, tam[0].size, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                 rgba.data());
    setSampling(GL_TEXTURE_2D);
    return tex;
  };
  set.hatchA = pack(0, 4);
  set.hatchB = pack(4, 2);
  glBindTexture(GL_TEXTURE_2D, 0);
  gl::checkError("uploading procedural textures");
  return set;
}

}  // namespace atelier
