// libFuzzer harness: any bytes -> the PNG/TIFF/JPEG decoder behind depth and colour
// images. Every input decodes or is refused with a reason; a decoded image has the
// type and size the decoder promises.
#include "../../src/io/image_codec.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  using namespace edgegrasp::io;
  std::string error;
  const cv::Mat m = codec::decode(data, size, error);
  if (m.empty() == error.empty())
    std::abort();
  if (!m.empty() &&
      (m.total() > codec::kMaxPixels || (m.depth() != CV_8U && m.depth() != CV_16U) ||
       m.channels() == 2 || m.channels() > 4))
    std::abort();
  return 0;
}
