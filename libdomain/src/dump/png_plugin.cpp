// The one OpenImageIO call of semireg, in a module of its own (libsemireg_png.so) that
// image_io.cpp loads on the first PNG write. OpenImageIO pulls in ~270 shared libraries (OpenCV,
// GDAL, ffmpeg, ...) whose loading cost ~0.5 s at every process start; only the --dump-dir
// panels need it. C interface: the module and the library may not share a C++ ABI assumption.
#include <OpenImageIO/imageio.h>

#include <cstddef>
#include <cstring>
#include <string>

extern "C" __attribute__((visibility("default"))) int semireg_png_write(const char* path, int width,
                                                                        int height,
                                                                        const unsigned char* rgb,
                                                                        char* error,
                                                                        size_t error_size) {
  auto fail = [&](const std::string& why) {
    if (error && error_size > 0) {
      std::strncpy(error, why.c_str(), error_size - 1);
      error[error_size - 1] = '\0';
    }
    return 1;
  };
  // By format name: the path may be a /proc/self/fd name without an extension.
  auto out = OIIO::ImageOutput::create("png");
  if (!out) return fail("cannot create a PNG writer: " + OIIO::geterror());
  const OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
  if (!out->open(path, spec)) return fail(out->geterror());
  if (!out->write_image(OIIO::TypeDesc::UINT8, rgb)) {
    const std::string err = out->geterror();
    out->close();
    return fail(err);
  }
  if (!out->close()) return fail(out->geterror());
  return 0;
}
