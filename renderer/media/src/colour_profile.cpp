#include "colour_profile.hpp"

#include <lcms2.h>
#include <webp/mux.h>

#include <algorithm>
#include <iterator>
#include <memory>

#include "atelier/core/error.hpp"

namespace atelier {

namespace {

using Profile = std::unique_ptr<void, cmsBool (*)(cmsHPROFILE)>;

std::vector<std::uint8_t> saved(cmsHPROFILE p) {
  cmsUInt32Number size = 0;
  if (!p || !cmsSaveProfileToMem(p, nullptr, &size) || size == 0)
    throw Error(ErrorCode::kInternal, "Little CMS could not make the sRGB profile");
  std::vector<std::uint8_t> bytes(size);
  if (!cmsSaveProfileToMem(p, bytes.data(), &size))
    throw Error(ErrorCode::kInternal, "Little CMS could not save the sRGB profile");
  return bytes;
}

}  // namespace

const std::vector<std::uint8_t>& srgbIccProfile() {
  static const std::vector<std::uint8_t> profile = [] {
    std::vector<std::uint8_t> bytes =
        saved(Profile(cmsCreate_sRGBProfile(), &cmsCloseProfile).get());
    // Little CMS dates the profile now: every image would differ by its second (ETags, resume,
    // byte-identical CLI and server). A fixed date (2026-01-01), then the profile ID (an MD5
    // over the header, date included) computed again over it.
    constexpr std::uint8_t kDate[12] = {0x07, 0xEA, 0, 1, 0, 1, 0, 0, 0, 0, 0, 0};
    std::copy(std::begin(kDate), std::end(kDate), bytes.begin() + 24);
    const Profile fixed(
        cmsOpenProfileFromMem(bytes.data(), static_cast<cmsUInt32Number>(bytes.size())),
        &cmsCloseProfile);
    if (!fixed || !cmsMD5computeID(fixed.get()))
      throw Error(ErrorCode::kInternal, "Little CMS could not read the sRGB profile back");
    return saved(fixed.get());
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
