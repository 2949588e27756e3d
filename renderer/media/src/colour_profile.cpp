#include "colour_profile.hpp"

#include <lcms2.h>
#include <webp/mux.h>

#include <memory>

#include "atelier/core/error.hpp"

namespace atelier {

const std::vector<std::uint8_t>& srgbIccProfile() {
  static const std::vector<std::uint8_t> profile = [] {
    const std::unique_ptr<void, cmsBool (*)(cmsHPROFILE)> p(cmsCreate_sRGBProfile(),
                                                            &cmsCloseProfile);
    cmsUInt32Number size = 0;
    if (!p || !cmsSaveProfileToMem(p.get(), nullptr, &size) || size == 0)
      throw Error(ErrorCode::kInternal, "Little CMS could not make the sRGB profile");
    std::vector<std::uint8_t> bytes(size);
    if (!cmsSaveProfileToMem(p.get(), bytes.data(), &size))
      throw Error(ErrorCode::kInternal, "Little CMS could not save the sRGB profile");
    return bytes;
  }();
  return profile;
}

std::vector<std::uint8_t> withSrgbProfile(const std::uint8_t* webp, std::size_t size) {
  const WebPData in{webp, size};
  const std::unique_ptr<WebPMux, void (*)(WebPMux*)> mux(WebPMuxCreate(&in, 0), &WebPMuxDelete);
  const std::vector<std::uint8_t>& icc = srgbIccProfile();
  const WebPData profile{icc.data(), icc.size()};
  if (!mux || WebPMuxSetChunk(mux.get(), "ICCP", &profile, 0) != WEBP_MUX_OK)
    throw Error(ErrorCode::kInternal, "libwebpmux could not add the colour profile");
  WebPData out;
  WebPDataInit(&out);
  if (WebPMuxAssemble(mux.get(), &out) != WEBP_MUX_OK)
    throw Error(ErrorCode::kInternal, "libwebpmux could not assemble the WebP file");
  std::vector<std::uint8_t> bytes(out.bytes, out.bytes + out.size);
  WebPDataClear(&out);
  return bytes;
}

}  // namespace atelier
