#include "diffbot/vision/centroid.hpp"

#include <algorithm>
#include <cstddef>

namespace diffbot::vision {
namespace {

// Square (Chebyshev) dilation by radius r of a w x h byte mask, separable: rows then columns.
void dilate(const std::vector<std::uint8_t>& in, std::vector<std::uint8_t>& out,
            std::vector<std::uint8_t>& tmp, int w, int h, int r) {
  const auto at = [w](int x, int y) { return static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + x; };
  tmp.assign(in.size(), 0);
  out.assign(in.size(), 0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (in[at(x, y)] == 0) continue;
      for (int k = std::max(0, x - r); k <= std::min(w - 1, x + r); ++k) tmp[at(k, y)] = 1;
    }
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (tmp[at(x, y)] == 0) continue;
      for (int k = std::max(0, y - r); k <= std::min(h - 1, y + r); ++k) out[at(x, k)] = 1;
    }
  }
}

/// The blob's bounding box padded by ring + 1, clipped to the image.
struct Window {
  int x0, y0, w, h;
  [[nodiscard]] std::size_t at(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
  }
};

/// The window, the blob's own pixels in it (ws.own), and `own` dilated by ring (ws.near) and ring + 1
/// (ws.far).
Window blob_window(const Image& rgb, const Segmentation& seg, const Component& c, CentroidWorkspace& ws,
                   int ring) {
  const int pad = ring + 1;
  const int x0 = std::max(0, c.x_min - pad), x1 = std::min(rgb.width - 1, c.x_max + pad);
  const int y0 = std::max(0, c.y_min - pad), y1 = std::min(rgb.height - 1, c.y_max + pad);
  const Window win{x0, y0, x1 - x0 + 1, y1 - y0 + 1};
  ws.own.assign(static_cast<std::size_t>(win.w) * static_cast<std::size_t>(win.h), 0);
  for (int i = 0; i < c.run_count; ++i) {
    const Run& r = seg.component_runs[static_cast<std::size_t>(c.first_run + i)];
    for (int x = r.x_begin; x < r.x_end; ++x) ws.own[win.at(x - x0, r.y - y0)] = 1;
  }
  dilate(ws.own, ws.near, ws.tmp, win.w, win.h, ring);
  dilate(ws.own, ws.far, ws.tmp, win.w, win.h, ring + 1);
  return win;
}

/// f: mean colour of the blob's own pixels; g: per-channel median of the background ring at exactly
/// ring + 1 (a median, so that a stray edge of another object in the ring does not shift it). False when
/// either has no pixel.
bool blob_and_background(const Image& rgb, const Mask& mask, const Window& win, CentroidWorkspace& ws,
                         double (&f)[3], double (&g)[3]) {
  double f_all[3] = {0, 0, 0};
  int nf = 0, n_all = 0;
  for (auto& ch : ws.ring) ch.clear();
  for (int y = 0; y < win.h; ++y) {
    for (int x = 0; x < win.w; ++x) {
      const std::size_t k = win.at(x, y);
      const std::uint8_t* p = rgb.pixel(x + win.x0, y + win.y0);
      if (ws.own[k] != 0) {
        // The blob colour from interior pixels (all four neighbours in the blob), not from partly covered
        // edge pixels, so that the weights integrate to the covered area.
        const auto w = static_cast<std::size_t>(win.w);
        const bool interior = x > 0 && y > 0 && x + 1 < win.w && y + 1 < win.h && ws.own[k - 1] != 0 &&
                              ws.own[k + 1] != 0 && ws.own[k - w] != 0 && ws.own[k + w] != 0;
        for (int j = 0; j < 3; ++j) f_all[j] += p[j];
        ++n_all;
        if (interior) {
          for (int j = 0; j < 3; ++j) f[j] += p[j];
          ++nf;
        }
      } else if (ws.far[k] != 0 && ws.near[k] == 0 && mask.at(x + win.x0, y + win.y0) == 0) {
        for (std::size_t j = 0; j < 3; ++j) ws.ring[j].push_back(p[j]);
      }
    }
  }
  const auto ng = static_cast<int>(ws.ring[0].size());
  for (std::size_t j = 0; j < 3 && ng > 0; ++j) {
    auto mid = ws.ring[j].begin() + ng / 2;
    std::nth_element(ws.ring[j].begin(), mid, ws.ring[j].end());
    g[j] = *mid;
  }
  if (nf == 0) {  // a blob without interior: all its pixels
    for (int j = 0; j < 3; ++j) f[j] = f_all[j];
    nf = n_all;
  }
  if (nf == 0 || ng == 0) return false;
  for (double& v : f) v /= nf;
  return true;
}

}  // namespace

Centroid coverage_centroid(const Image& rgb, const Mask& mask, const Segmentation& seg, int index,
                           CentroidWorkspace& ws, int ring) {
  const Component& c = seg.components[static_cast<std::size_t>(index)];
  Centroid binary{c.centroid_x(), c.centroid_y(), static_cast<double>(c.area), false};
  ring = std::max(ring, 1);
  const Window win = blob_window(rgb, seg, c, ws, ring);
  double f[3] = {0, 0, 0}, g[3] = {0, 0, 0};
  if (!blob_and_background(rgb, mask, win, ws, f, g)) return binary;
  double e[3], e2 = 0.0;
  for (int j = 0; j < 3; ++j) {
    e[j] = f[j] - g[j];
    e2 += e[j] * e[j];
  }
  if (e2 < 100.0) return binary;  // under 10 grey levels of contrast: the unmixing would be noise

  // Each pixel within `ring` of the blob weighs by how much of the blob's colour it holds over the
  // background's.
  double sw = 0.0, sx = 0.0, sy = 0.0;
  for (int y = 0; y < win.h; ++y) {
    for (int x = 0; x < win.w; ++x) {
      const std::size_t k = win.at(x, y);
      if (ws.near[k] == 0) continue;
      if (ws.own[k] == 0 && mask.at(x + win.x0, y + win.y0) != 0) continue;  // another blob's pixel
      const std::uint8_t* p = rgb.pixel(x + win.x0, y + win.y0);
      const double a = ((p[0] - g[0]) * e[0] + (p[1] - g[1]) * e[1] + (p[2] - g[2]) * e[2]) / e2;
      sw += a;
      sx += a * (x + win.x0 + 0.5);
      sy += a * (y + win.y0 + 0.5);
    }
  }
  if (!(sw > 0.5 * c.area)) return binary;  // the unmixing disagrees with the mask: do not trust it
  return {sx / sw, sy / sw, sw, true};
}

}  // namespace diffbot::vision
