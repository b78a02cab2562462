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

TEST(StereoCamera, NoiseHasTheConfiguredSpread) {
  StereoCameraConfig c;
  c.noise_std = 3.0;
  StereoCamera cam(c);
  Image l, r;
  cam.render(kStart, l, r);
  // The top rows see only the wall.
  double s = 0, s2 = 0;
  int n = 0;
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < l.width; ++x) {
      const double v = l.pixel(x, y)[1] - c.wall.g;
      s += v;
      s2 += v * v;
      ++n;
    }
  }
  EXPECT_NEAR(s / n, 0.0, 0.05);
  EXPECT_NEAR(std::sqrt(s2 / n), std::sqrt(9.0 + 1.0 / 12.0), 0.1);  // plus the rounding to 8 bits
}

TEST(StereoCamera, WallAboveTheHorizonFloorBelow) {
  StereoCamera cam(clean());
  Image l, r;
  cam.render(kStart, l, r);
  const StereoCameraConfig& c = cam.config();
  EXPECT_EQ(l.pixel(10, 10)[2], c.wall.b);
  EXPECT_EQ(l.pixel(10, 470)[2], c.floor.b);
}

TEST(StereoCamera, GainScalesAndTheGradientTiltsBrightness) {
  StereoCameraConfig c = clean();
  c.gain = 0.5;
  c.gain_gradient = 0.4;
  StereoCamera cam(c);
  Image l, r;
  cam.render(kStart, l, r);
  const double left_edge = l.pixel(0, 10)[2], right_edge = l.pixel(639, 10)[2];
  EXPECT_NEAR(left_edge, c.wall.b * 0.5 * (1.0 - 0.2 * 639.0 / 640.0), 0.6);
  EXPECT_NEAR(right_edge, c.wall.b * 0.5 * (1.0 + 0.2 * 639.0 / 640.0), 0.6);
}

TEST(StereoCamera, TheSameCircleHasPositiveDisparityBfOverZ) {
  StereoCamera cam(clean());
  const Eigen::Vector3d centre = cam.circle_centre(2);
  const auto l = cam.project(kGoal, Eye::kLeft, centre);
  const auto r = cam.project(kGoal, Eye::kRight, centre);
  ASSERT_TRUE(l && r);
  const double Z = 5.0 - 3.8 - 0.2;  // board plane minus the rig position
  EXPECT_NEAR(l->x() - r->x(), 0.3 * 400.0 / Z, 1e-9);
  EXPECT_NEAR(l->y(), r->y(), 1e-12);
  EXPECT_NEAR(0.5 * (l->x() + r->x()), 320.0, 1e-9);  // straight ahead of the rig centre
}

TEST(StereoCamera, AntiAliasedCircleCentroidIsTheProjectedCentre) {
  // Fronto-parallel view: a circle projects to a circle around the projected centre. The coverage read
  // back from the green channel (30 on the circle, 230 on the board) must put the centroid there.
  StereoCamera cam(clean());
  Image l, r;
  const Eigen::Vector3d pose(2.1, -0.8, 0.0);
  cam.render(pose, l, r);
  for (std::size_t i = 0; i < 5; ++i) {
    for (Eye eye : {Eye::kLeft, Eye::kRight}) {
      const Image& img = eye == Eye::kLeft ? l : r;
      const auto c = cam.project(pose, eye, cam.circle_centre(i));
      ASSERT_TRUE(c.has_value());
      double sw = 0, sx = 0, sy = 0;
      for (int y = static_cast<int>(c->y()) - 20; y <= static_cast<int>(c->y()) + 20; ++y) {
        for (int x = static_cast<int>(c->x()) - 20; x <= static_cast<int>(c->x()) + 20; ++x) {
          const double a = (230.0 - img.pixel(x, y)[1]) / 200.0;
          sw += a;
          sx += a * (x + 0.5);
          sy += a * (y + 0.5);
        }
      }
      EXPECT_NEAR(sx / sw, c->x(), 0.005) << i;
      EXPECT_NEAR(sy / sw, c->y(), 0.005) << i;
      EXPECT_NEAR(sw, 3.141592653589793 * std::pow(0.07 * 400.0 / 2.7, 2), 0.5);  // area in px
    }
  }
}

TEST(StereoCamera, TargetVisibilityFollowsTheFieldOfView) {
  StereoCamera cam(clean());
  EXPECT_TRUE(cam.target_visible(kStart, 3.0));
  EXPECT_TRUE(cam.target_visible(kGoal, 3.0));
  EXPECT_FALSE(cam.target_visible(Eigen::Vector3d(0, 0, 1.2), 3.0));   // looking away
  EXPECT_FALSE(cam.target_visible(Eigen::Vector3d(6, -0.8, 0), 3.0));  // behind the board
}

TEST(StereoCamera, AnOccluderHidesWhatIsBehindIt) {
  StereoCameraConfig c = clean();
  const Eigen::Vector3d centre = StereoCamera(c).circle_centre(4);
  // On the left camera's line of sight to circle 4, 0.5 m in front of the board.
  const Eigen::Vector2d eye(c.mount_forward, 0.5 * c.baseline);
  const double x = 4.5, y = eye.y() + (centre.y() - eye.y()) * (x - eye.x()) / (centre.x() - eye.x());
  c.occluders.push_back({{x, y}, 3.141592653589793, 0.3, 0.0, 1.5, {60, 60, 70}});
  StereoCamera cam(c);
  Image l, r;
  cam.render(kStart, l, r);
  const auto p = cam.project(kStart, Eye::kLeft, centre);
  ASSERT_TRUE(p.has_value());
  const std::uint8_t* px = l.pixel(static_cast<int>(p->x()), static_cast<int>(p->y()));
  EXPECT_EQ(px[0], 60);
  EXPECT_EQ(px[2], 70);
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
