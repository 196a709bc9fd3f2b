// An empty program that links OpenCV's imgcodecs (and so GDAL and its dependencies):
// the start-up floor every edgegrasp program had before it read and wrote images
// through Debian's codecs directly (bench_process.cpp compares against it).
#include <opencv2/imgcodecs.hpp>

int
main(int argc, char**)
{
  // A reference the linker keeps, never called.
  return argc > 1000 ? static_cast<int>(cv::haveImageReader("x.png")) : 0;
}
