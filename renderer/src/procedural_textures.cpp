#include "procedural_textures.hpp"

#include "procedural.hpp"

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
  const std::vector<GreyTexture> tam = makeTonalArtMap(seed);
  set.hatchingLevels = static_cast<int>(tam.size());
  set.hatching = gl::makeTexture();
  glBindTexture(GL_TEXTURE_2D_ARRAY, set.hatching.id());
  const int size = tam[0].size;
  glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_R8, size, size, set.hatchingLevels, 0, GL_RED,
               GL_UNSIGNED_BYTE, nullptr);
  for (int i = 0; i < set.hatchingLevels; ++i)
    glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, 0, 0, i, size, size, 1, GL_RED, GL_UNSIGNED_BYTE,
                    tam[i].texels.data());
  setSampling(GL_TEXTURE_2D_ARRAY);
  glBindTexture(GL_TEXTURE_2D_ARRAY, 0);
  glBindTexture(GL_TEXTURE_2D, 0);
  gl::checkError("uploading procedural textures");
  return set;
}

}  // namespace atelier
