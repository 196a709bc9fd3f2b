#include <edgegrasp/io/edge_image.h>
#include <edgegrasp/io/overlay.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

namespace edgegrasp {
namespace io {

namespace {

const cv::Scalar kPalette[] = {{255, 255, 0},   {255, 0, 255}, {0, 255, 255},
                               {255, 128, 0},   {128, 0, 255}, {0, 128, 255},
                               {255, 255, 255}, {128, 255, 0}};
const cv::Scalar kValid(0, 220, 0), kInvalid(40, 40, 255);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

int
overlapArea(const cv::Rect& a, const cv::Rect& b)
{
  return (a & b).area();
}

cv::Point2d
px(const Eigen::Vector2d& p)
{
  return {p.x(), p.y()};
}

// "3  0.84  5.2 cm"
std::string
labelText(int rank, const Grasp& g)
{
  char buf[64];
  std::snprintf(buf, sizeof buf, "%d  %.2f  %.1f cm", rank, g.score, 100.0 * g.width_m);
  return buf;
}

struct LegendItem {
  cv::Scalar colour;
  std::string text;
  bool line = false; // a grasp line rather than an edge swatch
};

} // namespace

std::vector<cv::Rect>
placeLabels(const std::vector<cv::Point>& anchors, const std::vector<cv::Size>& sizes,
            const cv::Rect& bounds, const std::vector<cv::Rect>& keep_clear)
{
  std::vector<cv::Rect> placed;
  placed.reserve(anchors.size());
  for (std::size_t k = 0; k < anchors.size(); ++k) {
    const cv::Size s = sizes[k];
    const int gap = std::max(2, s.height / 3);
    cv::Rect best;
    long best_cost = -1;
    // Rings of 16 places, nearest first: right of, above, left of, below the anchor,
    // then further out.
    for (int ring = 0; ring < 8; ++ring) {
      const double r = gap + ring * 0.9 * s.height;
      for (int a = 0; a < 16; ++a) {
        const double t = a * M_PI / 8.0;
        // The box's near corner at radius r in direction t.
        const double dx = r * std::cos(t), dy = -r * std::sin(t);
        int x = anchors[k].x + static_cast<int>(std::lround(dx));
        int y = anchors[k].y + static_cast<int>(std::lround(dy));
        if (dx < -0.3 * r)
          x -= s.width;
        else if (std::abs(dx) <= 0.3 * r)
          x -= s.width / 2;
        if (dy < -0.3 * r)
          y -= s.height;
        else if (std::abs(dy) <= 0.3 * r)
          y -= s.height / 2;
        cv::Rect c(x, y, s.width, s.height);
        // Outside the bounds costs most: pull it in and count what it then covers.
        long cost = 0;
        if ((c & bounds) != c) {
          cost += 4L * s.area();
          c.x = std::clamp(c.x, bounds.x, std::max(bounds.x, bounds.br().x - s.width));
          c.y = std::clamp(c.y, bounds.y, std::max(bounds.y, bounds.br().y - s.height));
        }
        for (const cv::Rect& p : placed)
          cost += 8L * overlapArea(c, p);
        for (const cv::Rect& q : keep_clear)
          cost += overlapArea(c, q);
        cost += ring; // nearer wins a tie
        if (best_cost < 0 || cost < best_cost) {
          best_cost = cost;
          best = c;
        }
      }
      // A free place on this ring ends the search.
      if (best_cost >= 0 && best_cost <= ring)
        break;
    }
    placed.push_back(best);
  }
  return placed;
}

namespace {

// Sizes that scale with the frame, against a 480-row one.
struct Metrics {
  double scale = 1, font = 0.42;
  int thin = 1, thick = 2, text_h = 0, baseline = 0, pad = 2;
};

Metrics
metricsFor(int W, int H)
{
  Metrics m;
  m.scale = std::max(0.75, std::min(W, H) / 480.0);
  m.font = 0.42 * m.scale;
  m.thin = std::max(1, static_cast<int>(std::lround(m.scale)));
  m.thick = std::max(2, static_cast<int>(std::lround(2 * m.scale)));
  m.text_h = cv::getTextSize("0", kFont, m.font, m.thin, &m.baseline).height;
  m.pad = std::max(2, m.text_h / 3);
  return m;
}

cv::Scalar
colourOf(const OverlayStyle& style, int k)
{
  if (style.valid && k < static_cast<int>(style.valid->size()))
    return (*style.valid)[k] ? kValid : kInvalid;
  return kPalette[k % 8];
}

int
rankOf(const OverlayStyle& style, int k)
{
  return style.ranks && k < static_cast<int>(style.ranks->size()) ? (*style.ranks)[k]
                                                                  : k + 1;
}

// Where the hand axis of a grasp meets the image (its position, projected).
Eigen::Vector2d
handPixel(const PlanResult& r, const Grasp& g)
{
  const double z = std::max(1e-6, g.position.z());
  return Eigen::Vector2d(r.camera.fx * g.position.x() / z + r.camera.cx,
                         r.camera.fy * g.position.y() / z + r.camera.cy);
}

// The contact segments and closing lines of the best n grasps, worst first so the best
// lie on top; returns the segments' boxes (for the labels to keep clear of).
std::vector<cv::Rect>
drawGrasps(cv::Mat& scene, const PlanResult& r, int n, const OverlayStyle& style,
           const Metrics& m)
{
  const int thin = m.thin, thick = m.thick;
  // Lines, worst first so the best lie on top.
  std::vector<cv::Rect> segment_boxes;
  for (int k = n - 1; k >= 0; --k) {
    const Grasp& g = r.grasps[k];
    const cv::Scalar col = colourOf(style, k);
    const bool hl = k == style.highlighted;
    for (const Contact& c : g.contacts) {
      const cv::Point2d a(c.pixel_segment[0], c.pixel_segment[1]),
          b(c.pixel_segment[2], c.pixel_segment[3]);
      if (hl)
        cv::line(scene, a, b, {255, 255, 255}, thick + 2 * thin, cv::LINE_AA);
      cv::line(scene, a, b, col, thick, cv::LINE_AA);
      segment_boxes.push_back(cv::Rect(cv::Point(a), cv::Point(b)) +
                              cv::Size(thick, thick) - cv::Point(thick / 2, thick / 2));
    }
    // Jaws: the closing line between the contacts; three fingers: each contact's line
    // to the hand axis.
    const bool three = g.contacts.size() == 3;
    const cv::Point2d hub = three ? px(handPixel(r, g)) : px(g.contacts[1].pixel);
    for (std::size_t c = 0; c + (three ? 0 : 1) < g.contacts.size(); ++c) {
      const cv::Point2d c0 = px(g.contacts[c].pixel);
      if (hl)
        cv::line(scene, c0, hub, {255, 255, 255}, thick + thin, cv::LINE_AA);
      cv::line(scene, c0, hub, col, hl ? thick : thin, cv::LINE_AA);
    }
  }

  return segment_boxes;
}

// The label "rank score width" of each of the best n grasps, placed best first (the
// best gets the nearest free place), drawn worst first; returns the label boxes.
std::vector<cv::Rect>
drawLabels(cv::Mat& scene, const PlanResult& r, int n, const OverlayStyle& style,
           const Metrics& m, const std::vector<cv::Rect>& segment_boxes)
{
  const int W = scene.cols, H = scene.rows, thin = m.thin, pad = m.pad;
  const double font = m.font;
  int baseline = m.baseline;
  // Labels, best first: the best gets the nearest free place.
  std::vector<cv::Point> anchors;
  std::vector<cv::Size> sizes;
  std::vector<std::string> texts;
  for (int k = 0; k < n; ++k) {
    const Grasp& g = r.grasps[k];
    texts.push_back(labelText(rankOf(style, k), g));
    const cv::Size t = cv::getTextSize(texts.back(), kFont, font, thin, &baseline);
    sizes.emplace_back(t.width + 2 * pad, t.height + baseline + 2 * pad);
    anchors.emplace_back(g.contacts.size() == 3 ? px(handPixel(r, g))
                                                : 0.5 * (px(g.contacts[0].pixel) +
                                                         px(g.contacts[1].pixel)));
  }
  const std::vector<cv::Rect> boxes =
      placeLabels(anchors, sizes, cv::Rect(0, 0, W, H), segment_boxes);
  for (int k = n - 1; k >= 0; --k) {
    const cv::Rect& b = boxes[k];
    const cv::Scalar col = colourOf(style, k);
    // A leader from the box to its grasp when the box sits off the grasp's middle.
    if (!b.contains(anchors[k])) {
      const cv::Point near(std::clamp(anchors[k].x, b.x, b.br().x - 1),
                           std::clamp(anchors[k].y, b.y, b.br().y - 1));
      cv::line(scene, anchors[k], near, col, thin, cv::LINE_AA);
    }
    cv::Mat roi = scene(b & cv::Rect(0, 0, W, H));
    roi = roi * 0.25; // a dark box: readable on any background
    cv::rectangle(scene, b, k == style.highlighted ? cv::Scalar(255, 255, 255) : col,
                  thin);
    cv::putText(scene, texts[k], cv::Point(b.x + pad, b.br().y - pad - baseline / 2),
                kFont, font, col, thin, cv::LINE_AA);
  }

  return boxes;
}

// The scene with the strip under it: the status, wrapped at spaces, then the legend.
cv::Mat
withStrip(const cv::Mat& scene, const OverlayStyle& style, const Metrics& m)
{
  const int W = scene.cols, H = scene.rows, thin = m.thin, thick = m.thick,
            text_h = m.text_h, pad = m.pad;
  const double font = m.font;
  int baseline = m.baseline;
  // The strip: status, then the legend, wrapped to the width.
  std::vector<LegendItem> items = {{{0, 0, 255}, "depth edge"},
                                   {{0, 120, 200}, "occluded side"},
                                   {{0, 220, 0}, "convex crease"},
                                   {{255, 90, 0}, "concave crease"},
                                   {{170, 170, 170}, "no-depth border"}};
  if (style.valid) {
    items.push_back({kValid, style.valid_word + " grasp", true});
    items.push_back({kInvalid, style.invalid_word + " grasp", true});
  }
  items.push_back({{235, 235, 235}, "label: rank  score  width", true});
  const int row_h = text_h + baseline + 2 * pad;
  const int swatch = 2 * text_h;
  // Rows of the strip: the status, wrapped at spaces to the width, then the legend
  // items, each row filled up to the width.
  struct Row {
    std::string status;
    std::vector<int> items;
  };
  const auto textWidth = [&](const std::string& t) {
    return cv::getTextSize(t, kFont, font, thin, &baseline).width;
  };
  std::vector<Row> rows;
  int x = pad;
  {
    std::string line, word;
    std::istringstream words(style.status);
    while (words >> word) {
      const std::string longer = line.empty() ? word : line + " " + word;
      if (!line.empty() && pad + textWidth(longer) > W - pad) {
        rows.push_back({line, {}});
        line = word;
      }
      else
        line = longer;
    }
    if (!line.empty())
      rows.push_back({line, {}});
    x = rows.empty() ? pad : pad + textWidth(rows.back().status) + 3 * pad;
    if (rows.empty())
      rows.emplace_back();
  }
  std::vector<int> widths(items.size(), 0);
  for (std::size_t i = 0; i < (style.legend ? items.size() : 0); ++i) {
    widths[i] = swatch + pad + textWidth(items[i].text) + 3 * pad;
    if (x + widths[i] > W && x > pad) { // wraps unless it starts a row already
      rows.emplace_back();
      x = pad;
    }
    rows.back().items.push_back(static_cast<int>(i));
    x += widths[i];
  }
  const int strip_h = static_cast<int>(rows.size()) * row_h + pad;
  cv::Mat img(H + strip_h, W, CV_8UC3, cv::Scalar(24, 24, 24));
  scene.copyTo(img(cv::Rect(0, 0, W, H)));
  int y = H + pad;
  for (const Row& row : rows) {
    x = pad;
    const int text_y = y + pad + text_h;
    if (!row.status.empty()) {
      cv::putText(img, row.status, {x, text_y}, kFont, font, {255, 255, 255}, thin,
                  cv::LINE_AA);
      x += textWidth(row.status) + 3 * pad;
    }
    for (const int i : row.items) {
      const LegendItem& it = items[i];
      const int mid = text_y - text_h / 2;
      if (it.line)
        cv::line(img, {x, mid}, {x + swatch, mid}, it.colour, thick, cv::LINE_AA);
      else
        cv::rectangle(img, cv::Rect(x, mid - thick, swatch, 2 * thick), it.colour,
                      cv::FILLED);
      cv::putText(img, it.text, {x + swatch + pad, text_y}, kFont, font,
                  {220, 220, 220}, thin, cv::LINE_AA);
      x += widths[i];
    }
    y += row_h;
  }
  return img;
}

} // namespace

cv::Mat
renderOverlay(const filters::OrganizedXYZ& xyz, const PlanResult& r,
              const OverlayStyle& style, OverlayLayout* layout)
{
  const Metrics m = metricsFor(xyz.width, xyz.height);
  // The scene dimmed so the candidates stand out.
  cv::Mat scene = renderEdgeImage(xyz, r.edge_labels, false, style.rgb) * 0.6;
  const int n = style.top > 0
                    ? std::min<int>(style.top, static_cast<int>(r.grasps.size()))
                    : static_cast<int>(r.grasps.size());
  const std::vector<cv::Rect> segment_boxes = drawGrasps(scene, r, n, style, m);
  const std::vector<cv::Rect> boxes = drawLabels(scene, r, n, style, m, segment_boxes);
  cv::Mat img = withStrip(scene, style, m);
  if (layout) {
    layout->labels = boxes;
    layout->strip = cv::Rect(0, xyz.height, xyz.width, img.rows - xyz.height);
    layout->scale = m.scale;
  }
  return img;
}

cv::Mat
renderOverlay(const filters::OrganizedXYZ& xyz, const PlanResult& r, int top,
              const std::vector<bool>* valid)
{
  OverlayStyle style;
  style.top = top;
  style.valid = valid;
  return renderOverlay(xyz, r, style);
}

} // namespace io
} // namespace edgegrasp
