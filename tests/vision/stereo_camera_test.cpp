#include "camera/stereo_camera.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "camera/row_output.hpp"
#include "pinhole_oracle.hpp"

namespace diffbot::sim {
namespace {

using oracle::Pinhole;
using oracle::PixelExpectation;
using oracle::Scene;
using vision::Image;

constexpr double kPi = std::numbers::pi;

StereoCameraConfig clean() {
  StereoCameraConfig c;
  c.noise_std = 0.0;
  return c;
}

const Eigen::Vector3d kStart(0.0, 0.0, 0.0);
const Eigen::Vector3d kGoal(3.8, -0.8, 0.0);

// The renderer rounds to 8 bits after mixing in float; a channel may therefore sit up to half a level from
// the exact value, plus float error on colours below 256 and coverages in [0, 1] (~1e-4 levels). 0.01 leaves
// room for that and nothing else.
constexpr double kRounding = 0.5 + 0.01;

std::string rgb_text(const std::uint8_t* p) {
  return std::to_string(p[0]) + "," + std::to_string(p[1]) + "," + std::to_string(p[2]);
}
std::string rgb_text(const Eigen::Vector3d& c) {
  return std::to_string(c(0)) + "," + std::to_string(c(1)) + "," + std::to_string(c(2));
}

struct OracleCounts {
  int value = 0, between = 0, ambiguous = 0, circle = 0, mixed_circle = 0, off = 0;
};

// Every pixel of one rendered clean image against the oracle's expectation, gain included.
OracleCounts compare_with_oracle(const StereoCameraConfig& c, const Eigen::Vector3d& pose, Eye eye,
                                 const Image& img) {
  const Scene scene(c);
  const Pinhole cam(c, pose, eye);
  OracleCounts n;
  oracle::for_each_expected_pixel(c, scene, cam, [&](int x, int y, const PixelExpectation& e) {
    const std::uint8_t* px = img.pixel(x, y);
    const double g = oracle::column_gain(c, x);
    if (e.kind == PixelExpectation::kAmbiguous) {
      ++n.ambiguous;
      return;
    }
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
      if (e.kind == PixelExpectation::kValue) {
        ok = ok && std::abs(px[k] - std::min(255.0, g * e.value(k))) <= kRounding;
      } else {
        ok = ok && px[k] >= std::min(255.0, g * e.lo(k)) - kRounding &&
             px[k] <= std::min(255.0, g * e.hi(k)) + kRounding;
      }
    }
    if (e.kind == PixelExpectation::kValue) {
      ++n.value;
      n.circle += e.circle;
    } else {
      ++n.between;
      n.mixed_circle += e.circle;
    }
    if (!ok && ++n.off <= 5) {
      ADD_FAILURE() << "pose " << pose.transpose() << (eye == Eye::kLeft ? " left" : " right") << " pixel "
                    << x << "," << y << ": " << rgb_text(px) << ", expected "
                    << (e.kind == PixelExpectation::kValue
                            ? rgb_text(g * e.value)
                            : rgb_text(g * e.lo) + " .. " + rgb_text(g * e.hi));
    }
  });
  return n;
}

// Circle coverage read back from one channel of a clean image window where only circle and board show:
// coverage = (board - value) / (board - circle).
struct Blob {
  double area = 0.0, u = 0.0, v = 0.0;  ///< [px^2], coverage-weighted centroid [px]
  int cols = 0, rows = 0;               ///< extent of the pixels with visible coverage
  double reach = 0.0;                   ///< bound on the distance of an outline pixel from the centroid
  bool inside = false;                  ///< the window lies inside the image
};
Blob read_blob(const Image& img, const Eigen::Vector2d& around, double half, int channel, double board,
               double circle) {
  Blob b;
  const int x0 = static_cast<int>(std::floor(around.x() - half)), x1 = static_cast<int>(around.x() + half);
  const int y0 = static_cast<int>(std::floor(around.y() - half)), y1 = static_cast<int>(around.y() + half);
  b.inside = x0 >= 0 && y0 >= 0 && x1 < img.width && y1 < img.height;
  if (!b.inside) return b;
  const auto coverage = [&](int x, int y) { return (board - img.pixel(x, y)[channel]) / (board - circle); };
  double su = 0.0, sv = 0.0;
  int cx0 = x1, cx1 = x0, cy0 = y1, cy1 = y0;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double a = coverage(x, y);
      b.area += a;
      su += a * (x + 0.5);
      sv += a * (y + 0.5);
      if (a > 0.0) {
        cx0 = std::min(cx0, x);
        cx1 = std::max(cx1, x);
        cy0 = std::min(cy0, y);
        cy1 = std::max(cy1, y);
      }
    }
  }
  b.u = su / b.area;
  b.v = sv / b.area;
  b.cols = cx1 - cx0 + 1;
  b.rows = cy1 - cy0 + 1;
  // Outline pixels lie within the covered box widened by a pixel (coverage too small to show in 8 bits is
  // only ever in the outermost column or row; the next one in holds several px^2).
  for (int y = cy0; y <= cy1; ++y) {
    for (int x = cx0; x <= cx1; ++x) {
      if (coverage(x, y) > 0.0) b.reach = std::max(b.reach, std::hypot(x + 0.5 - b.u, y + 0.5 - b.v) + 1.5);
    }
  }
  return b;
}

// What rounding to 8 bits can do to a blob's area: each pixel on the outline holds up to 0.5 / contrast of
// misplaced coverage. A convex outline crosses each grid line at most twice, so it passes through at most
// 2 (cols + 3) + 2 (rows + 3) pixels (its box is at most a pixel wider on each side than the covered one).
double rounding_area(const Blob& b, double contrast) {
  return (2.0 * (b.cols + 3) + 2.0 * (b.rows + 3)) * 0.5 / contrast;
}

// ---------------------------------------------------------------------------------------------------------
// Configuration and determinism.

TEST(StereoCamera, InvalidConfigurationsThrowNamingTheProblem) {
  const auto fails = [](auto edit, const char* word) {
    StereoCameraConfig c;
    edit(c);
    try {
      StereoCamera cam(c);
      ADD_FAILURE() << "accepted: " << word;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  };
  fails([](StereoCameraConfig& c) { c.width = 0; }, "size");
  fails([](StereoCameraConfig& c) { c.focal_px = -1; }, "focal");
  fails([](StereoCameraConfig& c) { c.baseline = 0; }, "baseline");
  fails([](StereoCameraConfig& c) { c.cx = 1000; }, "principal");
  fails([](StereoCameraConfig& c) { c.noise_std = -1; }, "noise");
  fails([](StereoCameraConfig& c) { c.supersampling = 0; }, "supersampling");
  fails([](StereoCameraConfig& c) { c.target.circles[0].u = 0.69; }, "circle");
  fails([](StereoCameraConfig& c) { c.occluders.push_back({{1, 0}, 0, 0.1, 1.0, 0.5, {}}); }, "occluder");
}

TEST(StereoCamera, SameSeedSameBytesOtherSeedOtherNoise) {
  StereoCameraConfig c;
  StereoCamera a(c), b(c);
  c.seed = 2;
  StereoCamera d(c);
  Image al, ar, bl, br, dl, dr;
  a.render(kStart, al, ar);
  b.render(kStart, bl, br);
  d.render(kStart, dl, dr);
  EXPECT_EQ(al.data, bl.data);
  EXPECT_EQ(ar.data, br.data);
  EXPECT_NE(al.data, dl.data);
  // Successive frames get fresh noise.
  a.render(kStart, bl, br);
  EXPECT_NE(al.data, bl.data);
}

TEST(StereoCamera, RenderEyeGivesRendersImageAndBothResize) {
  StereoCameraConfig c = clean();
  c.width = 320;
  c.height = 200;
  c.cx = 160.0;
  c.cy = 100.0;
  StereoCamera cam(c);
  Image l(7, 3), r, one(1000, 1000);
  const Eigen::Vector3d pose(2.0, -0.1, -0.3);
  cam.render(pose, l, r);
  for (const Image* img : {&l, &r}) {
    EXPECT_EQ(img->width, 320);
    EXPECT_EQ(img->height, 200);
    EXPECT_EQ(img->data.size(), 320u * 200u * 3u);
  }
  cam.render_eye(pose, Eye::kRight, one);
  EXPECT_EQ(one.width, 320);
  EXPECT_EQ(one.data, r.data);
  cam.render_eye(pose, Eye::kLeft, one);
  EXPECT_EQ(one.data, l.data);
  EXPECT_NE(l.data, r.data);
}

// ---------------------------------------------------------------------------------------------------------
// Geometry: the camera's projection against the hand-written pinhole.

TEST(StereoCamera, ProjectsTheDefaultTargetWhereAPinholeDoes) {
  // Worked by hand for the start pose: the rig centre is at (0.2, 0, 0.5), the left eye 0.15 m to its left,
  // circle 2 at the board centre (5, -0.8, 0.5). Left eye: X = 0.8 + 0.15 right, Y = 0, Z = 4.8.
  StereoCamera cam(clean());
  const auto l = cam.project(kStart, Eye::kLeft, cam.circle_centre(2));
  const auto r = cam.project(kStart, Eye::kRight, cam.circle_centre(2));
  ASSERT_TRUE(l && r);
  EXPECT_NEAR(l->x(), 320.0 + 400.0 * 0.95 / 4.8, 1e-9);
  EXPECT_NEAR(l->y(), 240.0, 1e-9);
  EXPECT_NEAR(r->x(), 320.0 + 400.0 * 0.65 / 4.8, 1e-9);
  EXPECT_NEAR(r->y(), 240.0, 1e-9);
  // A point 0.3 m above the board centre is above the image centre (v grows downwards).
  const auto up = cam.project(kStart, Eye::kLeft, Eigen::Vector3d(5.0, -0.8, 0.8));
  ASSERT_TRUE(up);
  EXPECT_NEAR(up->y(), 240.0 - 400.0 * 0.3 / 4.8, 1e-9);
  // Behind the camera there is no image point.
  EXPECT_FALSE(cam.project(kStart, Eye::kLeft, Eigen::Vector3d(-1.0, 0.0, 0.5)).has_value());
}

TEST(StereoCamera, ProjectIsTheIdealPinholeForAnyPoseAndMount) {
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int behind = 0, in_front = 0;
  for (int k = 0; k < 20; ++k) {
    StereoCameraConfig c = clean();
    c.focal_px = 300.0 + 200.0 * (unit(gen) + 1.0);
    c.baseline = 0.2 + 0.1 * unit(gen);
    c.cx = 320.0 + 50.0 * unit(gen);
    c.cy = 240.0 + 50.0 * unit(gen);
    c.mount_forward = 0.3 * unit(gen);
    c.mount_left = 0.2 * unit(gen);
    c.mount_height = 0.6 + 0.3 * unit(gen);
    StereoCamera cam(c);
    const Eigen::Vector3d pose(3.0 * unit(gen), 3.0 * unit(gen), kPi * unit(gen));
    for (Eye eye : {Eye::kLeft, Eye::kRight}) {
      const Pinhole ideal(c, pose, eye);
      for (int i = 0; i < 50; ++i) {
        const Eigen::Vector3d p(5.0 * unit(gen), 5.0 * unit(gen), 1.0 + unit(gen));
        const auto got = cam.project(pose, eye, p);
        const double depth = ideal.to_camera(p).z();
        if (std::abs(depth) < 0.05) continue;  // both formulae divide by ~0 there
        if (depth < 0.0) {
          EXPECT_FALSE(got.has_value()) << p.transpose();
          ++behind;
          continue;
        }
        ++in_front;
        const auto want = ideal.pixel(p);
        ASSERT_TRUE(got.has_value()) << p.transpose();
        // Two exact formulae in double: they differ by rounding, ~1e-13 of |u| (|u| < 1e5 px here).
        const double scale = 1.0 + want->norm();
        EXPECT_NEAR(got->x(), want->x(), 1e-11 * scale) << p.transpose();
        EXPECT_NEAR(got->y(), want->y(), 1e-11 * scale) << p.transpose();
      }
    }
  }
  EXPECT_GT(behind, 100);
  EXPECT_GT(in_front, 100);
}

TEST(StereoCamera, CircleCentresLieOnTheBoardAsSeenFromItsFront) {
  // u runs to the right of someone facing the board's front, v up, from the board centre.
  StereoCameraConfig c = clean();
  c.target.position = {1.0, 2.0};
  c.target.centre_height = 0.7;
  const auto centre_for = [&](double facing, std::size_t i) {
    c.target.facing = facing;
    return StereoCamera(c).circle_centre(i);
  };
  const TargetCircle& k = c.target.circles[0];  // u = -0.5, v = 0.12
  // Facing -x (the default): the viewer looks along +x, their right is -y.
  EXPECT_TRUE(centre_for(kPi, 0).isApprox(Eigen::Vector3d(1.0, 2.0 - k.u, 0.7 + k.v), 1e-12));
  // Facing +y: the viewer looks along -y, their right is -x.
  EXPECT_TRUE(centre_for(kPi / 2, 0).isApprox(Eigen::Vector3d(1.0 - k.u, 2.0, 0.7 + k.v), 1e-12));
  // Facing +x: the viewer looks along -x, their right is +y.
  EXPECT_TRUE(centre_for(0.0, 0).isApprox(Eigen::Vector3d(1.0, 2.0 + k.u, 0.7 + k.v), 1e-12));
}

// ---------------------------------------------------------------------------------------------------------
// The rendered image against the ray-cast scene.

TEST(StereoCamera, ShowsTheCircleColourAtProjectedCentresAndTheBackgroundAwayFromThem) {
  const StereoCameraConfig c = clean();
  StereoCamera cam(c);
  const Scene scene(c);
  const Eigen::Vector3d board_colour(230, 230, 230), red(200, 30, 40);
  for (const Eigen::Vector3d& pose : {kStart, kGoal, Eigen::Vector3d(2.0, -0.1, -0.3)}) {
    Image l, r;
    cam.render(pose, l, r);
    for (Eye eye : {Eye::kLeft, Eye::kRight}) {
      const Image& img = eye == Eye::kLeft ? l : r;
      const Pinhole ideal(c, pose, eye);
      const auto colour_at = [&](const Eigen::Vector3d& world) {
        const auto uv = ideal.pixel(world);
        EXPECT_TRUE(uv.has_value());
        const std::uint8_t* p = img.pixel(static_cast<int>(uv->x()), static_cast<int>(uv->y()));
        return Eigen::Vector3d(p[0], p[1], p[2]);
      };
      // The circles are >= 7 px across in these views: the pixel holding a projected centre is all circle.
      for (std::size_t i = 0; i < 5; ++i) {
        EXPECT_EQ(colour_at(scene.circle_centre(i)), red) << "circle " << i << " at " << pose.transpose();
      }
      // Board between the circles (>= 5.5 cm, >= 4 px, from any of them), wall above it, floor in front.
      if (pose == kStart) {
        for (double a : {-0.375, -0.125, 0.125, 0.375}) {
          EXPECT_EQ(colour_at(scene.board_point(a, 0.0)), board_colour) << a;
        }
        EXPECT_EQ(colour_at(scene.board_point(0.0, 0.25)), board_colour);
        EXPECT_EQ(colour_at(scene.board_point(0.0, 0.5)), Eigen::Vector3d(125, 135, 145));
        EXPECT_EQ(colour_at(Eigen::Vector3d(2.0, 0.5, 0.0)), Eigen::Vector3d(105, 100, 95));
      }
    }
  }
}

TEST(StereoCamera, CirclesAppearInTheirBoardOrderNotMirrored) {
  // From the start pose the viewer stands in front of the board: circle 0 (u = -0.5) must be leftmost and
  // circles with larger v higher in the image; a mirrored board would reverse one of the two.
  StereoCamera cam(clean());
  Image l, r;
  cam.render(kStart, l, r);
  std::vector<Blob> blobs;
  const Pinhole ideal(cam.config(), kStart, Eye::kLeft);
  const Scene scene(cam.config());
  for (std::size_t i = 0; i < 5; ++i) {
    blobs.push_back(read_blob(l, *ideal.pixel(scene.circle_centre(i)), 9.0, 1, 230.0, 30.0));
    ASSERT_TRUE(blobs.back().inside) << i;
  }
  for (std::size_t i = 0; i + 1 < 5; ++i) {
    EXPECT_LT(blobs[i].u + 15.0, blobs[i + 1].u) << i;  // 0.25 m apart at 4.8 m: 21 px
  }
  for (std::size_t i = 0; i < 5; ++i) {
    for (std::size_t j = 0; j < 5; ++j) {
      const double vi = cam.config().target.circles[i].v, vj = cam.config().target.circles[j].v;
      if (vi > vj) {
        EXPECT_LT(blobs[i].v + 3.0, blobs[j].v) << i << " above " << j;  // >= 6 cm apart: >= 5 px
      }
    }
  }
}

TEST(StereoCamera, EveryPixelIsWhatTheRayCastSceneGives) {
  // Scenes that reach every documented case: pure surfaces, circle edges at several supersampling rates,
  // board outlines and the horizon (4 x 4), the back of the board, a board reaching below the floor,
  // occluders in front of and behind the board, brightness gain with a gradient, an odd image size with an
  // off-centre principal point and another mount, and a board turned to face another way.
  struct Case {
    StereoCameraConfig config;
    std::vector<Eigen::Vector3d> poses;
  };
  std::vector<Case> cases;
  cases.push_back({clean(),
                   {kStart,
                    {2.5, -0.6, -0.35},
                    kGoal,
                    {2.0, -0.1, -0.3},
                    {1.0, 0.4, -0.5},
                    {4.5, -0.8, 0.0},
                    {4.55, -0.3, 0.9},
                    {6.5, -0.8, 3.0},
                    {0.0, 0.0, 1.2}}});
  {
    StereoCameraConfig c = clean();
    c.width = 641;
    c.height = 479;
    c.cx = 321.3;
    c.cy = 239.6;
    c.focal_px = 380.0;
    c.baseline = 0.25;
    c.mount_forward = 0.3;
    c.mount_left = 0.05;
    c.mount_height = 0.45;
    c.supersampling = 5;
    cases.push_back({c, {kStart, {2.0, -0.1, -0.3}}});
  }
  {
    StereoCameraConfig c = clean();
    c.width = 333;
    c.height = 97;
    c.cy = 50.0;
    c.cx = 166.5;
    c.focal_px = 250.0;
    c.supersampling = 1;
    cases.push_back({c, {kStart, {2.5, -0.6, -0.35}, kGoal}});
  }
  {
    StereoCameraConfig c = clean();
    c.target.centre_height = 0.2;  // from -0.1 to 0.5 m: the floor hides its lowest 10 cm
    c.supersampling = 64;
    cases.push_back({c, {kStart, {2.0, -0.1, -0.3}}});
  }
  {
    StereoCameraConfig c = clean();
    c.occluders.push_back({{3.0, -0.6}, kPi, 0.2, 0.0, 0.7, {60, 60, 70}});
    c.occluders.push_back({{4.5, -0.2}, 2.9, 0.4, 0.3, 1.5, {20, 90, 70}});
    c.occluders.push_back({{5.6, -1.2}, kPi, 0.6, 0.0, 1.2, {90, 20, 70}});  // behind the board, peeking out
    cases.push_back({c, {kStart, {2.5, -0.6, -0.35}, {2.0, -0.1, -0.3}}});
  }
  {
    StereoCameraConfig c = clean();
    c.gain = 0.6;
    c.gain_gradient = 0.3;
    cases.push_back({c, {kStart, kGoal}});
  }
  {
    StereoCameraConfig c = clean();
    c.target.position = {2.0, 4.0};
    c.target.facing = -kPi / 2;  // front towards -y
    cases.push_back({c, {{2.0, 0.0, kPi / 2}, {1.5, 1.0, 1.3}}});
  }
  OracleCounts total;
  for (const Case& k : cases) {
    StereoCamera cam(k.config);
    for (const Eigen::Vector3d& pose : k.poses) {
      Image l, r;
      cam.render(pose, l, r);
      for (Eye eye : {Eye::kLeft, Eye::kRight}) {
        const OracleCounts n = compare_with_oracle(k.config, pose, eye, eye == Eye::kLeft ? l : r);
        EXPECT_EQ(n.off, 0) << "pose " << pose.transpose();
        total.value += n.value;
        total.between += n.between;
        total.ambiguous += n.ambiguous;
        total.circle += n.circle;
        total.mixed_circle += n.mixed_circle;
      }
    }
  }
  // The comparison is not vacuous: nearly every pixel had an exact expectation, thousands on circles.
  EXPECT_GT(total.circle, 20000);
  EXPECT_GT(total.mixed_circle, 100);
  EXPECT_LT(total.between + total.ambiguous, total.value / 100);
  std::printf("oracle: %d exact (%d on circles), %d bounded, %d on edges not checked\n", total.value,
              total.circle, total.between, total.ambiguous);
}

// ---------------------------------------------------------------------------------------------------------
// Physics of the image: sizes, disparities and motion.

// Fronto-parallel views (the robot heading along +x, the board facing -x): a circle of radius rho at depth
// Z images as a circle of radius f rho / Z around its projected centre.
double depth_of_board(const StereoCameraConfig& c, const Eigen::Vector3d& pose) {
  return c.target.position.x() - pose.x() - c.mount_forward;
}

TEST(StereoCamera, CircleAreaIsPiTimesTheImagedRadiusSquaredAndGrowsAsTheRobotNears) {
  for (int n : {4, 16, 64}) {
    StereoCameraConfig c = clean();
    c.supersampling = n;
    StereoCamera cam(c);
    const Scene scene(c);
    double last_area = 0.0;
    for (double x : {0.0, 1.0, 2.1, 3.0, 3.8}) {
      const Eigen::Vector3d pose(x, -0.8, 0.0);
      Image l, r;
      cam.render(pose, l, r);
      const double Z = depth_of_board(c, pose), R = c.focal_px * 0.07 / Z;
      const Pinhole ideal(c, pose, Eye::kLeft);
      for (std::size_t i = 0; i < 5; ++i) {
        const Blob b = read_blob(l, *ideal.pixel(scene.circle_centre(i)), R + 3.0, 1, 230.0, 30.0);
        // Each sub-row's chord is exact; the midpoint rule over sub-rows of height h = 1/n errs by at most h
        // times the chord's variation within each, which is 4R over the circle (0 -> 2R -> 0).
        ASSERT_TRUE(b.inside) << "x " << x << " circle " << i;
        const double tolerance = 4.0 * R / n + rounding_area(b, 200.0);
        EXPECT_NEAR(b.area, kPi * R * R, tolerance) << "n " << n << " x " << x << " circle " << i;
        if (i == 2) {
          EXPECT_GT(b.area, last_area) << "x " << x;
          last_area = b.area;
        }
      }
    }
  }
}

TEST(StereoCamera, DisparityIsFocalTimesBaselineOverDepthAndRowsAgree) {
  StereoCameraConfig c = clean();
  StereoCamera cam(c);
  const Scene scene(c);
  for (const Eigen::Vector3d& pose : {kStart, Eigen::Vector3d(2.1, -0.4, 0.0), kGoal}) {
    Image l, r;
    cam.render(pose, l, r);
    const double Z = depth_of_board(c, pose), R = c.focal_px * 0.07 / Z;
    const Pinhole left(c, pose, Eye::kLeft), right(c, pose, Eye::kRight);
    for (std::size_t i = 0; i < 5; ++i) {
      const Blob bl = read_blob(l, *left.pixel(scene.circle_centre(i)), R + 3.0, 1, 230.0, 30.0);
      const Blob br = read_blob(r, *right.pixel(scene.circle_centre(i)), R + 3.0, 1, 230.0, 30.0);
      ASSERT_TRUE(bl.inside && br.inside) << "Z " << Z << " circle " << i;
      // Each sub-row's chord is centred on the circle's u, but pixels hold their coverage at their centres:
      // an end pixel holding a fraction a of a sub-row sits (1 - a) / 2 px off that part's centre, a moment
      // of at most 1/8; two ends per sub-row over 2R of rows give at most (2R / 4) / area. Rounding adds
      // the misplaced coverage of the outline pixels times their lever.
      const auto centroid_error = [&](const Blob& b) {
        return (2.0 * R / 4.0 + rounding_area(b, 200.0) * b.reach) / b.area;
      };
      const auto rounding_shift = [&](const Blob& b) { return rounding_area(b, 200.0) * b.reach / b.area; };
      EXPECT_NEAR(bl.u - br.u, c.focal_px * c.baseline / Z, centroid_error(bl) + centroid_error(br))
          << "Z " << Z << " circle " << i;
      // Both eyes see the same rows with the same chords: only the rounding differs.
      EXPECT_NEAR(bl.v, br.v, rounding_shift(bl) + rounding_shift(br)) << "Z " << Z << " circle " << i;
    }
  }
}

// Centroid, area and height of a circle's image by the oracle's chords: exact in u, on the camera's sub-rows
// in v, each row's coverage held at the row's centre as the image holds it.
struct ChordBlob {
  double u = 0.0, v = 0.0, area = 0.0, height = 0.0;
};
ChordBlob chord_blob(const StereoCameraConfig& c, const Eigen::Vector3d& pose, Eye eye, std::size_t i) {
  const Scene scene(c);
  const Pinhole cam(c, pose, eye);
  const int n = c.supersampling;
  ChordBlob b;
  double su = 0.0, sv = 0.0;
  for (int y = 0; y < c.height; ++y) {
    for (int j = 0; j < n; ++j) {
      const auto s = scene.circle_span(cam, i, y + (j + 0.5) / n);
      if (!s) continue;
      const double len = (s->second - s->first) / n;
      b.area += len;
      b.height += 1.0 / n;
      su += len * 0.5 * (s->first + s->second);
      sv += len * (y + 0.5);
    }
  }
  b.u = su / b.area;
  b.v = sv / b.area;
  return b;
}

TEST(StereoCamera, TurningOrSteppingLeftMovesTheTargetRightByTheProjectedAmount) {
  StereoCameraConfig c = clean();
  StereoCamera cam(c);
  const Scene scene(c);
  const Eigen::Vector3d base(2.1, -0.8, 0.0);
  Image l0, r0;
  cam.render(base, l0, r0);
  const Pinhole ideal0(c, base, Eye::kLeft);
  const double R = c.focal_px * 0.07 / depth_of_board(c, base);
  const Blob still = read_blob(l0, *ideal0.pixel(scene.circle_centre(2)), R + 3.0, 1, 230.0, 30.0);
  // Turning left (theta > 0) or moving left (+y) moves what is ahead to the right of the image, and the
  // other way round; 0.1 rad or 0.2 m are tens of pixels here.
  const std::vector<std::pair<Eigen::Vector3d, double>> moves = {
      {{2.1, -0.8, 0.1}, +1.0},  {{2.1, -0.8, 0.2}, +1.0}, {{2.1, -0.8, -0.1}, -1.0},
      {{2.1, -0.8, -0.2}, -1.0}, {{2.1, -0.6, 0.0}, +1.0}, {{2.1, -1.0, 0.0}, -1.0}};
  for (const auto& [pose, side] : moves) {
    Image l, r;
    cam.render(pose, l, r);
    const Pinhole ideal(c, pose, Eye::kLeft);
    const Blob b = read_blob(l, *ideal.pixel(scene.circle_centre(2)), 1.3 * R + 3.0, 1, 230.0, 30.0);
    ASSERT_TRUE(b.inside) << pose.transpose();
    EXPECT_GT(side * (b.u - still.u), 10.0) << pose.transpose();
    // Oblique views image the circle as an ellipse, whose centroid is not the projected centre: compare
    // with the oracle's chords. In u the pixel binning adds a moment of at most 1/4 per row of the ellipse
    // (as for the disparity); everything else is the rounding of outline pixels.
    const ChordBlob want = chord_blob(c, pose, Eye::kLeft, 2);
    const double rounding = rounding_area(b, 200.0);
    EXPECT_NEAR(b.area, want.area, rounding) << pose.transpose();
    EXPECT_NEAR(b.u, want.u, (want.height / 4.0 + rounding * b.reach) / b.area) << pose.transpose();
    EXPECT_NEAR(b.v, want.v, rounding * b.reach / b.area) << pose.transpose();
  }
}

// ---------------------------------------------------------------------------------------------------------
// Image formation: noise and gain.

// The colours of a scene's surfaces.
std::vector<Eigen::Vector3d> palette(const StereoCameraConfig& c) {
  const Scene scene(c);
  std::vector<Eigen::Vector3d> out;
  for (std::size_t k = 0; k < scene.class_count(); ++k) out.push_back(scene.colour(static_cast<int>(k)));
  return out;
}

// Whether pixel (x, y) and its eight neighbours hold one and the same colour of `colours`.
bool flat_surface(const Image& img, int x, int y, const std::vector<Eigen::Vector3d>& colours) {
  if (x < 1 || y < 1 || x + 1 >= img.width || y + 1 >= img.height) return false;
  const std::uint8_t* p = img.pixel(x, y);
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const std::uint8_t* q = img.pixel(x + dx, y + dy);
      if (q[0] != p[0] || q[1] != p[1] || q[2] != p[2]) return false;
    }
  }
  return std::any_of(colours.begin(), colours.end(),
                     [&](const Eigen::Vector3d& s) { return s(0) == p[0] && s(1) == p[1] && s(2) == p[2]; });
}

// Residuals noisy - clean, per channel sample, where the clean image shows one surface (flat_surface) and is
// far enough from 0 and 255 that no noise sample is clamped.
std::vector<double> flat_residuals(const Image& noisy, const Image& clean_img,
                                   const std::vector<Eigen::Vector3d>& colours, double margin) {
  std::vector<double> out;
  for (int y = 1; y + 1 < clean_img.height; ++y) {
    for (int x = 1; x + 1 < clean_img.width; ++x) {
      if (!flat_surface(clean_img, x, y, colours)) continue;
      const std::uint8_t* p = clean_img.pixel(x, y);
      for (int k = 0; k < 3; ++k) {
        if (p[k] < margin || p[k] > 255.0 - margin) continue;
        out.push_back(static_cast<double>(noisy.pixel(x, y)[k]) - p[k]);
      }
    }
  }
  return out;
}

double mean_of(const std::vector<double>& r) {
  double s = 0.0;
  for (double v : r) s += v;
  return s / static_cast<double>(r.size());
}
double std_of(const std::vector<double>& r) {
  const double m = mean_of(r);
  double s = 0.0;
  for (double v : r) s += (v - m) * (v - m);
  return std::sqrt(s / static_cast<double>(r.size()));
}
double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double ma = mean_of(a), mb = mean_of(b);
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

// The renderer draws its noise from a seeded table of 65536 N(0, 1) samples: a statistic of N rendered
// samples scatters like one of N independent samples plus one of the table's 65536. Five standard errors.
double five_sigma(double per_sample_sd, std::size_t n) {
  return 5.0 * per_sample_sd * std::sqrt(1.0 / static_cast<double>(n) + 1.0 / 65536.0);
}

TEST(StereoCamera, NoiseIsZeroMeanGaussianWithTheConfiguredStdAfterTheGain) {
  for (const double sigma : {2.0, 8.0}) {
    for (const double gain : {1.0, 0.6}) {  // 0.6 keeps every scaled colour an integer
      StereoCameraConfig c = clean();
      c.gain = gain;
      StereoCamera quiet(c);
      c.noise_std = sigma;
      c.seed = 7;
      StereoCamera noisy(c);
      Image ql, qr, nl, nr;
      quiet.render(kStart, ql, qr);
      noisy.render(kStart, nl, nr);
      // The maximum of 65536 normal samples is below 5 sigma: no clamping within that margin.
      std::vector<Eigen::Vector3d> colours = palette(c);
      for (Eigen::Vector3d& k : colours) k *= gain;
      const std::vector<double> res = flat_residuals(nl, ql, colours, 5.0 * sigma + 1.0);
      ASSERT_GT(res.size(), 300000u);
      // Rounding integer levels plus N(0, s^2) to integers adds 1/12 to the variance (Sheppard) for s >= 1.
      // The gain applies to the scene, not to the noise added after it.
      const double sd = std::sqrt(sigma * sigma + 1.0 / 12.0);
      EXPECT_NEAR(mean_of(res), 0.0, five_sigma(sd, res.size())) << sigma << " " << gain;
      // The sample std scatters by sd / sqrt(2 N).
      EXPECT_NEAR(std_of(res), sd, five_sigma(sd, res.size()) / std::sqrt(2.0)) << sigma << " " << gain;
      // Gaussian, not merely of that spread: |round(e)| <= k exactly when |e| < k + 1/2.
      const double k = std::floor(sigma);
      const double p = std::erf((k + 0.5) / (sigma * std::sqrt(2.0)));
      double inside = 0.0;
      for (double v : res) inside += std::abs(v) <= k;
      EXPECT_NEAR(inside / static_cast<double>(res.size()), p,
                  five_sigma(std::sqrt(p * (1.0 - p)), res.size()))
          << sigma << " " << gain;
    }
  }
}

TEST(StereoCamera, NoiseIsIndependentAcrossChannelsPixelsEyesAndFrames) {
  StereoCameraConfig c = clean();
  StereoCamera quiet(c);
  c.noise_std = 3.0;
  StereoCamera noisy(c);
  Image ql, qr, l1, r1, l2, r2;
  quiet.render(kStart, ql, qr);
  noisy.render(kStart, l1, r1);
  noisy.render(kStart, l2, r2);
  // Residuals over the top rows, which see only the wall (its channels 125..145: no clamping).
  const auto residual = [&](const Image& img, const Image& base, int channel, int dx) {
    std::vector<double> out;
    for (int y = 0; y < 150; ++y) {
      for (int x = 0; x + 1 < c.width; ++x) {
        out.push_back(static_cast<double>(img.pixel(x + dx, y)[channel]) - base.pixel(x + dx, y)[channel]);
      }
    }
    return out;
  };
  const std::vector<double> red = residual(l1, ql, 0, 0);
  // The sample correlation of N independent pairs scatters by 1 / sqrt(N): five of that.
  const double bound = 5.0 / std::sqrt(static_cast<double>(red.size()));
  EXPECT_NEAR(correlation(red, residual(l1, ql, 1, 0)), 0.0, bound);  // the next channel
  EXPECT_NEAR(correlation(red, residual(l1, ql, 0, 1)), 0.0, bound);  // the next pixel
  EXPECT_NEAR(correlation(red, residual(r1, qr, 0, 0)), 0.0, bound);  // the other eye
  EXPECT_NEAR(correlation(red, residual(l2, ql, 0, 0)), 0.0, bound);  // the next frame
  EXPECT_NE(l1.data, l2.data);                                        // a fresh draw per frame
}

TEST(StereoCamera, GainScalesBrightnessLinearlyAcrossTheImageAndClamps) {
  const StereoCameraConfig nominal_config = clean();
  const std::vector<Eigen::Vector3d> colours = palette(nominal_config);
  StereoCamera nominal(nominal_config);
  Image nl, nr;
  nominal.render(kStart, nl, nr);
  for (const auto& [gain, gradient] :
       std::vector<std::pair<double, double>>{{0.5, 0.0}, {1.6, 0.0}, {0.8, 0.4}, {1.2, -0.3}, {3.0, 0.0}}) {
    StereoCameraConfig c = clean();
    c.gain = gain;
    c.gain_gradient = gradient;
    StereoCamera cam(c);
    Image l, r;
    cam.render(kStart, l, r);
    int checked = 0, clamped = 0;
    for (int y = 1; y + 1 < c.height; ++y) {
      for (int x = 1; x + 1 < c.width; ++x) {
        // Pixels of one surface in the nominal image (3 x 3 alike, a scene colour) hold an exact integer
        // colour c: the scaled image must hold round(g(x) c), with g linear in x from gain (1 - gradient / 2)
        // at the left image edge to gain (1 + gradient / 2) at the right one.
        const std::uint8_t* p = nl.pixel(x, y);
        if (!flat_surface(nl, x, y, colours)) continue;
        const double g = gain * (1.0 + gradient * ((x + 0.5) / c.width - 0.5));
        for (int k = 0; k < 3; ++k) {
          const double want = std::min(255.0, g * p[k]);
          EXPECT_NEAR(l.pixel(x, y)[k], want, kRounding) << x << "," << y << " gain " << gain;
          clamped += want == 255.0;
          ++checked;
        }
      }
    }
    EXPECT_GT(checked, 500000);
    if (gain == 3.0) {
      EXPECT_GT(clamped, checked / 2);  // saturates at 255 instead of wrapping
    }
  }
}

// ---------------------------------------------------------------------------------------------------------
// The scene's surfaces and visibility.

TEST(StereoCamera, SurfaceAtIsTheNearestSurfaceAlongTheRay) {
  std::vector<StereoCameraConfig> scenes(3, clean());
  scenes[1].occluders.push_back({{3.0, -0.6}, kPi, 0.2, 0.0, 0.7, {60, 60, 70}});
  scenes[1].occluders.push_back({{4.2, -0.5}, kPi + 0.7, 0.8, 0.2, 0.9, {20, 90, 70}});
  scenes[1].occluders.push_back({{4.3, -0.9}, kPi - 0.6, 0.8, 0.3, 0.7, {90, 20, 70}});  // crossing the last
  scenes[1].occluders.push_back({{5.5, -0.8}, kPi, 2.0, 0.0, 1.5, {10, 10, 10}});        // behind the board
  scenes[2].target.centre_height = 0.2;  // partly below the floor
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> pu(0.0, 640.0), pv(0.0, 480.0), px(-1.0, 4.6), py(-2.5, 1.0),
      pt(-1.0, 1.0);
  std::vector<Eigen::Vector3d> poses = {
      kStart, kGoal, {2.0, -0.1, -0.3}, {4.55, -0.3, 0.9}, {6.5, -0.8, 3.0}};
  for (int i = 0; i < 5; ++i) poses.emplace_back(px(gen), py(gen), pt(gen));
  int checked = 0, skipped = 0;
  std::vector<int> classes(16, 0);
  for (const StereoCameraConfig& c : scenes) {
    StereoCamera cam(c);
    const Scene scene(c);
    for (const Eigen::Vector3d& pose : poses) {
      for (Eye eye : {Eye::kLeft, Eye::kRight}) {
        const Pinhole ideal(c, pose, eye);
        for (int k = 0; k < 400; ++k) {
          const double u = pu(gen), v = pv(gen);
          const int want = scene.robust_class(ideal, u, v);
          if (want < 0) {
            ++skipped;
            continue;
          }
          ++checked;
          ++classes[static_cast<std::size_t>(want)];
          EXPECT_EQ(cam.surface_at(pose, eye, u, v), want) << pose.transpose() << " at " << u << "," << v;
        }
      }
    }
  }
  EXPECT_LT(skipped, checked / 1000);
  // Every kind of surface was met: wall, floor, both sides of the board, circles, each occluder.
  for (int k : {0, 1, 2, 3, 9, 10, 11, 12}) EXPECT_GT(classes[static_cast<std::size_t>(k)], 0) << k;
  EXPECT_GT(classes[4] + classes[5] + classes[6] + classes[7] + classes[8], 10);
}

TEST(StereoCamera, TargetIsVisibleWhenEveryRimProjectsInsideBothImages) {
  const StereoCameraConfig c = clean();
  StereoCamera cam(c);
  const Scene scene(c);
  const double margin = 3.0;
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> px(-1.0, 4.6), py(-2.5, 1.0), pt(-1.2, 1.2);
  int agreed = 0, visible = 0;
  for (int k = 0; k < 300; ++k) {
    const Eigen::Vector3d pose(px(gen), py(gen), pt(gen));
    // Clearance: how far inside the margin the worst rim point of any circle is, in either image.
    double clearance = std::numeric_limits<double>::infinity(), radius = 0.0;
    for (Eye eye : {Eye::kLeft, Eye::kRight}) {
      const Pinhole ideal(c, pose, eye);
      if (!scene.in_front_of_board(ideal.centre())) clearance = -std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < 5; ++i) {
        const TargetCircle& t = c.target.circles[i];
        for (int a = 0; a < 720; ++a) {
          const double phi = 2.0 * kPi * a / 720.0;
          const auto uv =
              ideal.pixel(scene.board_point(t.u + t.radius * std::cos(phi), t.v + t.radius * std::sin(phi)));
          if (!uv) {
            clearance = -std::numeric_limits<double>::infinity();
            continue;
          }
          clearance = std::min({clearance, uv->x() - margin, uv->y() - margin, c.width - margin - uv->x(),
                                c.height - margin - uv->y()});
          if (const auto mid = ideal.pixel(scene.circle_centre(i)))
            radius = std::max(radius, (*uv - *mid).norm());
        }
      }
    }
    // A camera may test fewer rim points: a polygon of m >= 32 of them sags inside the rim by at most
    // R (1 - cos(pi / m)) < 0.005 R. Poses that close to the margin may go either way.
    if (std::abs(clearance) < 0.005 * radius + 1e-6) continue;
    ++agreed;
    visible += clearance > 0.0;
    EXPECT_EQ(cam.target_visible(pose, margin), clearance > 0.0) << pose.transpose() << " " << clearance;
  }
  EXPECT_GT(agreed, 280);
  EXPECT_GT(visible, 20);
  EXPECT_GT(agreed - visible, 20);
  EXPECT_TRUE(cam.target_visible(kStart, margin));
  EXPECT_TRUE(cam.target_visible(kGoal, margin));
}

TEST(StereoCamera, AnOccluderHidesWhatIsBehindItAndNothingInFront) {
  StereoCameraConfig c = clean();
  const Scene plain(c);
  const Eigen::Vector3d centre = plain.circle_centre(4);
  // A post on the left camera's line of sight to circle 4, 3 m in front of the board; the right camera's
  // line of sight passes 14 cm beside it (~30 px).
  const Pinhole left(c, kStart, Eye::kLeft), right(c, kStart, Eye::kRight);
  const Eigen::Vector3d eye = left.centre();
  const double x = 2.0, y = eye.y() + (centre.y() - eye.y()) * (x - eye.x()) / (centre.x() - eye.x());
  c.occluders.push_back({{x, y}, kPi, 0.1, 0.0, 1.5, {60, 60, 70}});
  StereoCamera cam(c);
  Image l, r;
  cam.render(kStart, l, r);
  const Eigen::Vector2d p = *left.pixel(centre), q = *right.pixel(centre);
  EXPECT_EQ(rgb_text(l.pixel(static_cast<int>(p.x()), static_cast<int>(p.y()))), "60,60,70");
  EXPECT_EQ(rgb_text(r.pixel(static_cast<int>(q.x()), static_cast<int>(q.y()))), "200,30,40");
}

TEST(StereoCamera, AHiddenOccluderChangesNoPixel) {
  // A panel behind the board, smaller than the board as seen from the start: no ray reaches it, so every
  // byte must stay as it was (the pixels on circle edges included, which the camera computes exactly
  // when only one circle and the board front are in the pixel).
  StereoCameraConfig c = clean();
  StereoCamera plain(c);
  c.occluders.push_back({{5.5, -0.8}, kPi, 0.3, 0.3, 0.7, {20, 90, 70}});
  StereoCamera behind(c);
  const Scene scene(c);
  for (Eye eye : {Eye::kLeft, Eye::kRight}) {
    const Pinhole ideal(c, kStart, eye);
    for (int k = 0; k < 4; ++k) {
      const double a = k % 2 == 0 ? -0.15 : 0.15, b = k < 2 ? -0.2 : 0.2;  // its corners, 0.5 m behind
      const auto uv = ideal.pixel(Eigen::Vector3d(5.5, -0.8 - a, 0.5 + b));
      ASSERT_TRUE(uv.has_value());
      ASSERT_EQ(scene.classify(ideal, uv->x(), uv->y()), Scene::kFront) << "the panel must be hidden";
    }
  }
  Image pl, pr, bl, br;
  plain.render(kStart, pl, pr);
  behind.render(kStart, bl, br);
  for (const auto& [a, b] : {std::pair{&pl, &bl}, std::pair{&pr, &br}}) {
    int differ = 0;
    for (int y = 0; y < a->height; ++y) {
      for (int x = 0; x < a->width; ++x) {
        if (rgb_text(a->pixel(x, y)) != rgb_text(b->pixel(x, y)) && ++differ <= 3) {
          ADD_FAILURE() << (a == &pl ? "left" : "right") << " pixel " << x << "," << y << ": "
                        << rgb_text(a->pixel(x, y)) << " without the panel, " << rgb_text(b->pixel(x, y))
                        << " with it";
        }
      }
    }
    EXPECT_EQ(differ, 0) << (a == &pl ? "left" : "right");
  }
}

// ---------------------------------------------------------------------------------------------------------
// The renderer's own fast paths against its slow ones (test hooks), its bytes, its row kernels.

TEST(StereoCamera, ExactCircleCoverageAgreesWithDenseSampling) {
  StereoCamera cam(clean());
  const Eigen::Vector3d pose(2.0, -0.1, -0.3);  // oblique view: the circles are ellipses
  const auto centre = cam.project(pose, Eye::kLeft, cam.circle_centre(0));
  ASSERT_TRUE(centre.has_value());
  int edge_pixels = 0;
  for (int dy = -12; dy <= 12; dy += 3) {
    for (int dx = -12; dx <= 12; ++dx) {
      const int x = static_cast<int>(centre->x()) + dx, y = static_cast<int>(centre->y()) + dy;
      const double sampled = cam.sampled_circle_coverage(pose, Eye::kLeft, x, y, 0, 128);
      const double exact = cam.exact_circle_coverage(pose, Eye::kLeft, x, y, 0, 128);
      EXPECT_NEAR(exact, sampled, 0.01) << x << "," << y;
      edge_pixels += sampled > 0.0 && sampled < 1.0;
    }
  }
  EXPECT_GT(edge_pixels, 10);
}

TEST(StereoCamera, RowIntervalsClassifyCornersLikePointTests) {
  // render() classifies corners row by row in closed form; classify() at every corner is the reference.
  StereoCameraConfig c = clean();
  StereoCamera cam(c);
  c.occluders.push_back({{3.0, -0.6}, 3.141592653589793, 0.2, 0.0, 0.7, {60, 60, 70}});
  StereoCamera occluded(c);
  for (StereoCamera* k : {&cam, &occluded}) {
    for (const Eigen::Vector3d& pose : {kStart, kGoal, Eigen::Vector3d(2.0, -0.1, -0.3),
                                        Eigen::Vector3d(1.0, 0.4, -0.5), Eigen::Vector3d(6.5, -0.8, 3.0)}) {
      for (Eye eye : {Eye::kLeft, Eye::kRight}) {
        const auto rows = k->corner_classes(pose, eye, false);
        const auto ref = k->corner_classes(pose, eye, true);
        ASSERT_EQ(rows.size(), ref.size());
        // They may differ only on a boundary (a corner exactly on an edge, decided by rounding either way):
        // there a point 1e-7 px away must see the surface the rows gave.
        std::size_t differ = 0, off_boundary = 0;
        for (std::size_t i = 0; i < rows.size(); ++i) {
          if (rows[i] == ref[i]) continue;
          ++differ;
          const double u = static_cast<double>(i % 641), v = static_cast<double>(i / 641);
          bool seen = false;
          for (double du : {-1e-7, 1e-7}) {
            for (double dv : {-1e-7, 1e-7})
              seen = seen || k->surface_at(pose, eye, u + du, v + dv) == rows[i];
          }
          off_boundary += !seen;
        }
        EXPECT_EQ(off_boundary, 0u) << pose.transpose();
        EXPECT_LT(differ, rows.size() / 500) << pose.transpose();
      }
    }
  }
}

TEST(StereoCamera, BoardSeenFromBehindShowsNoCircles) {
  StereoCamera cam(clean());
  Image l, r;
  cam.render(Eigen::Vector3d(7.0, -0.8, 3.141592653589793), l, r);
  int reddish = 0;
  for (int y = 0; y < l.height; ++y) {
    for (int x = 0; x < l.width; ++x) reddish += l.pixel(x, y)[0] > l.pixel(x, y)[1] + 60;
  }
  EXPECT_EQ(reddish, 0);
}

// FNV-1a of an image's bytes.
std::uint64_t fnv1a(const std::vector<std::uint8_t>& bytes) {
  std::uint64_t h = 1469598103934665603ULL;
  for (std::uint8_t b : bytes) h = (h ^ b) * 1099511628211ULL;
  return h;
}

#if defined(__x86_64__) && defined(__GLIBCXX__) && defined(__GLIBC__)
TEST(StereoCamera, KeepsItsBytesForTheDefaultScene) {
  // FNV-1a hashes of the default scene at the start, half way and the goal (one camera, in that order): an
  // unintended change to any byte of the image formation shows here. Recorded on x86-64 with glibc's libm
  // and libstdc++'s normal_distribution; elsewhere those may round differently.
  StereoCamera cam{StereoCameraConfig{}};
  const std::uint64_t expected[3][2] = {{0x201fb86b4e14d7c0ULL, 0xf2c71cc487d551aaULL},
                                        {0x14924ae19cbc452cULL, 0x44b41b0ac6216d58ULL},
                                        {0xb9d3e860a88804e8ULL, 0x97915d888726f5d6ULL}};
  const Eigen::Vector3d poses[3] = {kStart, {2.5, -0.6, -0.35}, kGoal};
  for (int i = 0; i < 3; ++i) {
    Image l, r;
    cam.render(poses[i], l, r);
    EXPECT_EQ(fnv1a(l.data), expected[i][0]) << i;
    EXPECT_EQ(fnv1a(r.data), expected[i][1]) << i;
  }
}
#endif

TEST(RowOutput, EveryVectorisedVariantGivesThePortableBytes) {
  using detail::SimdLevel;
  std::mt19937_64 gen(7);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  std::vector<float> table(1U << 16);
  for (float& t : table) t = 6.0f * normal(gen);  // large enough to clamp at both ends
  std::uniform_real_distribution<float> colour(0.0f, 255.0f), gain(0.3f, 2.0f);
  const std::vector<SimdLevel> levels = detail::available_simd_levels();
  ASSERT_EQ(levels.front(), SimdLevel::kPortable);
  for (std::size_t n : {1U, 2U, 3U, 4U, 5U, 15U, 16U, 17U, 31U, 33U, 63U, 1920U, 1923U}) {
    std::vector<float> c(n), g(n);
    for (std::size_t i = 0; i < n; ++i) {
      c[i] = i % 5 == 0 ? std::round(colour(gen)) : colour(gen);
      g[i] = i % 7 == 0 ? 1.0f : gain(gen);
    }
    for (const float* t : {static_cast<const float*>(table.data()), static_cast<const float*>(nullptr)}) {
      std::vector<std::uint8_t> want(n);
      detail::RowScratch scratch;
      std::uint64_t want_state = 12345;
      for (int row = 0; row < 3; ++row) {  // successive rows continue the stream
        detail::output_row(SimdLevel::kPortable, c.data(), g.data(), t, want_state, want.data(), n, scratch);
      }
      for (SimdLevel level : levels) {
        std::vector<std::uint8_t> got(n);
        detail::RowScratch fresh;
        std::uint64_t state = 12345;
        for (int row = 0; row < 3; ++row) {
          detail::output_row(level, c.data(), g.data(), t, state, got.data(), n, fresh);
        }
        EXPECT_EQ(got, want) << detail::simd_level_name(level) << " n " << n << (t ? " noisy" : " clean");
        EXPECT_EQ(state, want_state) << detail::simd_level_name(level) << " n " << n;
      }
    }
  }
}

TEST(RowOutput, TakesOneSplitmixDrawPerFourSamplesLowQuarterFirst) {
  // Table entry i holds i, so each output byte shows its 16-bit index (mod 256, on a zero colour).
  std::vector<float> table(1U << 16);
  for (std::size_t i = 0; i < table.size(); ++i) table[i] = static_cast<float>(i % 200);
  const std::size_t n = 6;  // one full draw and half of a second
  const std::vector<float> c(n, 0.0f), g(n, 1.0f);
  std::uint64_t s = 99, expect_state = 99;
  const std::uint64_t d0 = detail::splitmix64(expect_state), d1 = detail::splitmix64(expect_state);
  for (detail::SimdLevel level : detail::available_simd_levels()) {
    std::vector<std::uint8_t> out(n);
    detail::RowScratch scratch;
    s = 99;
    detail::output_row(level, c.data(), g.data(), table.data(), s, out.data(), n, scratch);
    EXPECT_EQ(s, expect_state) << detail::simd_level_name(level);
    const std::uint64_t quarters[6] = {d0 & 0xFFFF, (d0 >> 16) & 0xFFFF, (d0 >> 32) & 0xFFFF,
                                       d0 >> 48,    d1 & 0xFFFF,         (d1 >> 16) & 0xFFFF};
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(out[i], quarters[i] % 200) << detail::simd_level_name(level) << " " << i;
    }
  }
}

}  // namespace
}  // namespace diffbot::sim
