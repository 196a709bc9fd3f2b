#include <edgegrasp/io/edge_image.h>
#include <edgegrasp/io/overlay.h>

#include <opencv2/imgproc.hpp>

#include <string>

namespace edgegrasp {
namespace io {

cv::Mat
renderOverlay(const filters::OrganizedXYZ& xyz, const PlanResult& r, int top,
              const std::vector<bool>* valid)
{
  cv::Mat img = renderEdgeImage(xyz, r.edge_labels, false);
  // Dim the edge map so the candidates stand out.
  img = img * 0.6;
  static const cv::Scalar palette[] = {{255, 255, 0},   {255, 0, 255}, {0, 255, 255},
                                       {255, 128, 0},   {128, 0, 255}, {0, 128, 255},
                                       {255, 255, 255}, {128, 255, 0}};
  const int n = top > 0 ? std::min<int>(top, static_cast<int>(r.grasps.size()))
                        : static_cast<int>(r.grasps.size());
  for (int k = n - 1; k >= 0; --k) {
    const Grasp& g = r.grasps[k];
    cv::Scalar col = palette[k % 8];
    if (valid && k < static_cast<int>(valid->size()))
      col = (*valid)[k] ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 0, 255);
    for (const Contact& c : g.contacts)
      cv::line(img, cv::Point2d(c.pixel_segment[0], c.pixel_segment[1]),
               cv::Point2d(c.pixel_segment[2], c.pixel_segment[3]), col, 2,
               cv::LINE_AA);
    cv::line(img, cv::Point2d(g.contacts[0].pixel.x(), g.contacts[0].pixel.y()),
             cv::Point2d(g.contacts[1].pixel.x(), g.contacts[1].pixel.y()), col, 1,
             cv::LINE_AA);
    const cv::Point2d mid =
        0.5 * (cv::Point2d(g.contacts[0].pixel.x(), g.contacts[0].pixel.y()) +
               cv::Point2d(g.contacts[1].pixel.x(), g.contacts[1].pixel.y()));
    cv::putText(img, std::to_string(k + 1), mid + cv::Point2d(3, -3),
                cv::FONT_HERSHEY_SIMPLEX, 0.4, col, 1, cv::LINE_AA);
  }
  return img;
}

} // namespace io
} // namespace edgegrasp
