// Still formats: lossless WebP keeps every pixel (transparent ones too), lossy WebP and JPEG
// decode close to the original, JPEG is composited on the matte, and names, extensions and
// qualities are checked.
#include <gtest/gtest.h>

#include <cstdio>  // before jpeglib.h, which uses FILE

#include <jpeglib.h>
#include <lcms2.h>
#include <webp/decode.h>
#include <webp/demux.h>

#include <cmath>
#include <cstdlib>
#include <memory>

#include "atelier/core/error.hpp"
#include "atelier/media/image_format.hpp"
#include "atelier/media/png.hpp"

namespace atelier {
namespace {

// Smooth gradients (what lossy codecs are for), an alpha ramp and fully transparent pixels
// with colour under them.
Image testImage() {
  Image img(67, 41);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      std::uint8_t* p = img.pixel(x, y);
      p[0] = static_cast<std::uint8_t>(x * 255 / 66);
      p[1] = static_cast<std::uint8_t>(y * 255 / 40);
      p[2] = static_cast<std::uint8_t>((x + y) * 255 / 106);
      p[3] = x < 10 ? 0 : static_cast<std::uint8_t>(std::min(255, x * 8));
    }
  return img;
}

Image decodeWebp(const std::vector<std::uint8_t>& bytes) {
  Image img;
  std::uint8_t* rgba = WebPDecodeRGBA(bytes.data(), bytes.size(), &img.width, &img.height);
  if (!rgba) return img;
  img.rgba.assign(rgba, rgba + static_cast<std::size_t>(img.width) * img.height * 4);
  WebPFree(rgba);
  return img;
}

double meanAbsDifference(const Image& a, const Image& b, int channels) {
  double sum = 0;
  for (std::size_t i = 0; i < a.rgba.size(); i += 4)
    for (int c = 0; c < channels; ++c) sum += std::abs(a.rgba[i + c] - b.rgba[i + c]);
  return sum / (static_cast<double>(a.rgba.size()) / 4 * channels);
}

TEST(ImageFormat, LosslessWebpDecodesToExactlyThePixels) {
  const Image img = testImage();
  EncodeOptions o;
  o.format = ImageFormat::kWebp;
  const std::vector<std::uint8_t> webp = encodeImage(img, o);
  ASSERT_GE(webp.size(), 12u);
  EXPECT_EQ(std::string(webp.begin() + 8, webp.begin() + 12), "WEBP");
  const Image back = decodeWebp(webp);
  ASSERT_EQ(back.width, img.width);
  ASSERT_EQ(back.height, img.height);
  EXPECT_EQ(back.rgba, img.rgba) << "lossless WebP changed pixels (the colour under alpha 0?)";
  // ...and so the same pixels as the PNG.
  EXPECT_EQ(decodeImage(encodePng(img)).rgba, back.rgba);
}

TEST(ImageFormat, LossyWebpIsCloseAndSmallerAtLowQuality) {
  Image img = testImage();
  for (std::size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;
  EncodeOptions o;
  o.format = ImageFormat::kWebp;
  o.quality = 90;
  const Image back = decodeWebp(encodeImage(img, o));
  ASSERT_EQ(back.width, img.width);
  EXPECT_LT(meanAbsDifference(img, back, 3), 6.0);  // q90: a few levels on smooth gradients
  o.quality = 10;
  const auto low = encodeImage(img, o);
  o.quality = 95;
  EXPECT_LT(low.size(), encodeImage(img, o).size());
}

TEST(ImageFormat, JpegIsCompositedOnTheMatte) {
  const Image img = testImage();
  EncodeOptions o;
  o.format = ImageFormat::kJpeg;
  o.quality = 95;
  o.matte = {32, 64, 128};
  const std::vector<std::uint8_t> jpeg = encodeImage(img, o);
  ASSERT_GE(jpeg.size(), 3u);
  EXPECT_EQ(jpeg[0], 0xFF);
  EXPECT_EQ(jpeg[1], 0xD8);
  const Image back = decodeImage(jpeg);
  ASSERT_EQ(back.width, img.width);
  // The reference: the image over the matte, opaque.
  Image composited = img;
  for (std::size_t i = 0; i < composited.rgba.size(); i += 4) {
    const int a = img.rgba[i + 3];
    for (int c = 0; c < 3; ++c)
      composited.rgba[i + c] =
          static_cast<std::uint8_t>((img.rgba[i + c] * a + o.matte[c] * (255 - a) + 127) / 255);
    composited.rgba[i + 3] = 255;
  }
  EXPECT_LT(meanAbsDifference(composited, back, 3), 6.0);  // q95 on gradients
  EXPECT_NEAR(back.pixel(2, 20)[2], 128, 8) << "transparent pixels show the matte";
}

// The profile a file carries, read the way viewers read it: WebP's ICCP chunk (libwebp's
// demuxer), JPEG's APP2 ICC_PROFILE markers (libjpeg's reader).
std::vector<std::uint8_t> webpProfile(const std::vector<std::uint8_t>& file) {
  const WebPData data{file.data(), file.size()};
  const std::unique_ptr<WebPDemuxer, void (*)(WebPDemuxer*)> demux(WebPDemux(&data),
                                                                   &WebPDemuxDelete);
  WebPChunkIterator chunk;
  if (!demux || !WebPDemuxGetChunk(demux.get(), "ICCP", 1, &chunk)) return {};
  std::vector<std::uint8_t> icc(chunk.chunk.bytes, chunk.chunk.bytes + chunk.chunk.size);
  WebPDemuxReleaseChunkIterator(&chunk);
  return icc;
}

std::vector<std::uint8_t> jpegProfile(const std::vector<std::uint8_t>& file) {
  jpeg_decompress_struct info{};
  jpeg_error_mgr err{};
  info.err = jpeg_std_error(&err);
  jpeg_create_decompress(&info);
  jpeg_mem_src(&info, file.data(), static_cast<unsigned long>(file.size()));
  jpeg_save_markers(&info, JPEG_APP0 + 2, 0xFFFF);
  jpeg_read_header(&info, TRUE);
  JOCTET* icc = nullptr;
  unsigned int size = 0;
  std::vector<std::uint8_t> out;
  if (jpeg_read_icc_profile(&info, &icc, &size)) out.assign(icc, icc + size);
  std::free(icc);
  jpeg_destroy_decompress(&info);
  return out;
}

// What Little CMS makes of a profile: an RGB display profile whose description names sRGB.
std::string profileDescription(const std::vector<std::uint8_t>& icc) {
  cmsHPROFILE p = cmsOpenProfileFromMem(icc.data(), static_cast<cmsUInt32Number>(icc.size()));
  if (!p) return "not a profile";
  char text[256] = {};
  cmsGetProfileInfoASCII(p, cmsInfoDescription, "en", "US", text, sizeof text);
  const bool rgb =
      cmsGetColorSpace(p) == cmsSigRgbData && cmsGetDeviceClass(p) == cmsSigDisplayClass;
  cmsCloseProfile(p);
  return rgb ? text : "not an RGB display profile";
}

// WebP (still and lossless, still and lossy) and JPEG say their colour space: each carries an
// sRGB ICC profile that Little CMS reads back as one, and the pixels are what they were.
TEST(ImageFormat, WebpAndJpegCarryAnSrgbProfile) {
  const Image img = testImage();
  for (const int quality : {-1, 80}) {
    EncodeOptions o;
    o.format = ImageFormat::kWebp;
    o.quality = quality;
    const std::vector<std::uint8_t> webp = encodeImage(img, o);
    const std::vector<std::uint8_t> icc = webpProfile(webp);
    ASSERT_FALSE(icc.empty()) << "quality " << quality << ": no ICCP chunk";
    EXPECT_NE(profileDescription(icc).find("sRGB"), std::string::npos) << profileDescription(icc);
    if (quality < 0) {
      int w = 0, h = 0;
      std::uint8_t* back = WebPDecodeRGBA(webp.data(), webp.size(), &w, &h);
      ASSERT_NE(back, nullptr);
      EXPECT_EQ(std::vector<std::uint8_t>(back, back + img.rgba.size()), img.rgba)
          << "the profile changed the pixels";
      WebPFree(back);
    }
  }
  EncodeOptions j;
  j.format = ImageFormat::kJpeg;
  const std::vector<std::uint8_t> icc = jpegProfile(encodeImage(img, j));
  ASSERT_FALSE(icc.empty()) << "no APP2 ICC_PROFILE";
  EXPECT_NE(profileDescription(icc).find("sRGB"), std::string::npos) << profileDescription(icc);
  // The profile is the same in every process (Little CMS would date it now): its creation
  // date is fixed.
  EXPECT_EQ(icc[24], 0x07);
  EXPECT_EQ(icc[25], 0xEA);
  EXPECT_EQ(std::vector<std::uint8_t>(icc.begin() + 26, icc.begin() + 36),
            (std::vector<std::uint8_t>{0, 1, 0, 1, 0, 0, 0, 0, 0, 0}));
}

TEST(ImageFormat, NamesExtensionsAndQualities) {
  EXPECT_EQ(imageFormatNamed("WebP"), ImageFormat::kWebp);
  EXPECT_EQ(imageFormatNamed("jpg"), ImageFormat::kJpeg);
  EXPECT_EQ(imageFormatOfPath("a/b.JPEG"), ImageFormat::kJpeg);
  EXPECT_EQ(imageFormatOfPath("x.png"), ImageFormat::kPng);
  EXPECT_THROW(imageFormatNamed("tiff"), Error);
  try {
    imageFormatOfPath("out.tif");
    ADD_FAILURE() << "an unknown extension was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    EXPECT_EQ(e.field(), "output");
    EXPECT_NE(std::string(e.what()).find("'.tif'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(imageFormatOfPath("noextension"), Error);
  EncodeOptions o;
  o.quality = 50;
  EXPECT_THROW(validateEncodeOptions(o), Error) << "quality means nothing for PNG";
  o.format = ImageFormat::kJpeg;
  EXPECT_NO_THROW(validateEncodeOptions(o));
  o.quality = 0;
  EXPECT_THROW(validateEncodeOptions(o), Error);
  o.format = ImageFormat::kWebp;
  EXPECT_NO_THROW(validateEncodeOptions(o));
  o.quality = 101;
  EXPECT_THROW(validateEncodeOptions(o), Error);
  EXPECT_STREQ(mimeType(ImageFormat::kWebp), "image/webp");
  EXPECT_STREQ(fileExtension(ImageFormat::kJpeg), "jpg");
}

}  // namespace
}  // namespace atelier
