#pragma once
/// Synthetic stereo camera: renders the left and right RGB images of a planar target carrying coloured
/// circles, seen from the robot's true pose, for the closed loop on the host. Its geometry, how a pixel is
/// formed (exact circle coverage, supersampling elsewhere, gain, noise) and where the cost goes:
/// docs/vision.md, "The rendered camera: geometry, image formation, cost". Deterministic: the same
/// configuration and calls give the same bytes on every CPU.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "camera/lens.hpp"
#include "camera/row_output.hpp"
#include "diffbot/vision/colour_mask.hpp"
#include "diffbot/vision/image.hpp"

namespace diffbot::sim {

struct Rgb8 {
  std::uint8_t r = 0, g = 0, b = 0;
};

/// The printed target's circle colour (vision::TargetColour, the product's), as the renderer paints it.
inline constexpr Rgb8 kTargetRed{vision::TargetColour{}.r, vision::TargetColour{}.g,
                                 vision::TargetColour{}.b};

/// A circle on the target board, in board coordinates: u to the right and v up as seen by someone facing the
/// board's front, from the board centre.
struct TargetCircle {
  double u = 0.0;        ///< [m]
  double v = 0.0;        ///< [m]
  double radius = 0.07;  ///< [m]
  Rgb8 colour = kTargetRed;
};

/// The default pattern: five red circles of radius 7 cm spread over 1 m, each at its own height (steps of
/// 6 cm), so that a circle's height identifies it and a zig-zag cannot be mistaken for its mirror image.
[[nodiscard]] std::vector<TargetCircle> default_target_circles();

/// A vertical rectangular board. Defaults: 1.2 m beyond the paper's desired pose [3.8 -0.8 0] along its
/// heading, facing the robot, centred at the camera height (the rig is 1.0 m from it at the goal).
struct PlanarTarget {
  Eigen::Vector2d position{5.0, -0.8};  ///< world (x, y) of the board centre [m]
  double centre_height = 0.5;           ///< [m]
  double facing = 3.141592653589793;    ///< world heading of the board's front normal [rad] (pi: towards -x)
  double width = 1.4;                   ///< [m] circles keep >= 0.11 m from the edges: their centroid
  double height = 0.6;                  ///< [m] windows then see only board (>= 8 px at 5 m)
  Rgb8 colour{230, 230, 230};
  std::vector<TargetCircle> circles = default_target_circles();
};

/// A vertical rectangle standing on the floor plan at `position`, e.g. a post partly hiding the target.
struct Occluder {
  Eigen::Vector2d position{4.0, -0.8};  ///< world (x, y) of its centre line [m]
  double facing = 3.141592653589793;    ///< [rad]
  double width = 0.1;                   ///< [m]
  double z_min = 0.0, z_max = 2.0;      ///< [m]
  Rgb8 colour{60, 60, 70};
};

struct StereoCameraConfig {
  int width = 640;
  int height = 480;
  double focal_px = 400.0;  ///< f [px]: 77 degrees horizontal field of view at 640 px
  double baseline = 0.30;   ///< b [m]
  double cx = 320.0;        ///< principal point [px]
  double cy = 240.0;
  double mount_forward = 0.2;  ///< rig centre in the robot frame [m]
  double mount_left = 0.0;
  double mount_height = 0.5;
  PlanarTarget target{};
  std::vector<Occluder> occluders{};
  Rgb8 wall{125, 135, 145};
  Rgb8 floor{105, 100, 95};
  double gain = 1.0;           ///< brightness multiplier (1 = nominal)
  double gain_gradient = 0.0;  ///< relative gain change from the left to the right image edge
  double noise_std = 2.0;      ///< [grey levels] white Gaussian noise per channel; 0 renders clean images
  std::uint64_t seed = 1;
  int supersampling = 16;  ///< samples per axis on pixels at circle edges
  /// Lens distortion and the right camera's misalignment (camera/lens.hpp); off by default, and then the
  /// images are exactly the pinhole renderer's. When active, `baseline` is the true one.
  LensModel lens{};

  /// Empty when valid, else what is wrong.
  [[nodiscard]] std::string validate() const;
};

enum class Eye : std::uint8_t { kLeft, kRight };

class LensStage;

class StereoCamera {
 public:
  /// Throws std::invalid_argument with validate()'s message.
  explicit StereoCamera(StereoCameraConfig config);
  ~StereoCamera();
  StereoCamera(StereoCamera&&) noexcept;
  StereoCamera& operator=(StereoCamera&&) noexcept;

  /// Renders both images from the robot's world pose [x, y, theta]. Resizes the images. Deterministic: the
  /// same seed and the same sequence of calls give the same bytes, on every CPU. About 1.1-1.5 ms for a
  /// 640 x 480 pair with noise (0.3-0.6 ms clean) on one core; allocates only on the first call.
  void render(const Eigen::Vector3d& robot_world_pose, vision::Image& left, vision::Image& right);
  void render_eye(const Eigen::Vector3d& robot_world_pose, Eye eye, vision::Image& out);

  /// Pixel coordinates (u, v) of a world point in one camera (through the lens when there is one); nullopt
  /// behind the camera.
  [[nodiscard]] std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& robot_world_pose, Eye eye,
                                                       const Eigen::Vector3d& world_point) const;
  /// World position of circle i's centre.
  [[nodiscard]] Eigen::Vector3d circle_centre(std::size_t i) const;
  /// True when every circle (its whole rim) projects into both images at least margin_px inside the border
  /// and the camera sees the board's front. Ignores occluders.
  [[nodiscard]] bool target_visible(const Eigen::Vector3d& robot_world_pose, double margin_px) const;

  [[nodiscard]] const StereoCameraConfig& config() const { return config_; }

  /// Surface classes of the scene: wall, floor, board front, board back, then circles, then occluders.
  static constexpr int kWall = 0, kFloor = 1, kBoardFront = 2, kBoardBack = 3, kFirstCircle = 4;

 private:
  /// One camera: optical centre and axes in the world.
  struct View {
    Eigen::Vector3d centre, x_axis, y_axis, z_axis;
  };
  /// An image bounding box: of a circle on the board from its bounding square's projection, of a plane
  /// rectangle, or of the part of an occluder on one side of the board's plane (empty when there is none).
  struct Box {
    double u_min = 0.0, u_max = 0.0, v_min = 0.0, v_max = 0.0;
    [[nodiscard]] bool contains(double u, double v) const {
      return u >= u_min && u <= u_max && v >= v_min && v <= v_max;
    }
    /// Whether it reaches into pixel row y, or pixel column x.
    [[nodiscard]] bool reaches_row(int y) const { return y + 1 >= v_min && y <= v_max; }
    [[nodiscard]] bool reaches_column(int x) const { return x + 1 >= u_min && x <= u_max; }
  };
  /// The image of a convex plane polygon clipped to the view: its corners in pixel coordinates, in order, or
  /// `everywhere` when it reaches the optical centre (then it could be seen anywhere).
  struct ImagePolygon {
    static constexpr int kMax = 16;  ///< a quadrilateral gains at most one corner per clipping plane
    int n = 0;
    bool everywhere = false;
    double u[kMax] = {}, v[kMax] = {};
    /// Its bounding box, widened by a margin against rounding (empty when it is empty).
    [[nodiscard]] Box box() const;
    /// The range of u where it meets the strip y0 <= v <= y1, widened as the box (lo > hi: nowhere).
    [[nodiscard]] std::pair<double, double> strip(double y0, double y1) const;
  };
  /// A rectangle seen from one view. For the ray d(u, v) through pixel coordinates (u, v), the denominator
  /// n.d and the numerators of the in-plane coordinates are affine in (u, v): a plane is a homography.
  struct Quad {
    Eigen::Vector3d dn, nu, nv;  ///< affine forms [c0, cu, cv]: value = c0 + cu u + cv v
    double k = 0.0;              ///< n.(P0 - C): the ray parameter of the hit is k / (n.d)
    double half_u = 0.0, half_v = 0.0;
    double u_min = 0.0, u_max = 0.0, v_min = 0.0, v_max = 0.0;  ///< image bounding box (can be the image)
    int cls = 0;
    bool front = true;
    /// Occluders: where the parts on the camera's side of the board's plane (which can hide the board) and
    /// beyond it (which the board hides wherever it is seen) can be seen in the image, each within a margin
    /// of the image; the near part also as its image. A slab of a tolerance far above rounding around the
    /// plane belongs to both parts.
    ImagePolygon near_image;
    Box near, far;
  };
  [[nodiscard]] View make_view(const Eigen::Vector3d& pose, Eye eye) const;
  void build_quads(const View& view);
  /// The circles' forms and image boxes in the view, from the board's quad (built first).
  void build_circles(const View& view, const Eigen::Vector3d& board_centre);
  /// Image bounding box of a rectangle of half sizes hu, hv centred at p0, facing `facing`: bounding boxes
  /// let most pixels skip the plane intersections.
  [[nodiscard]] Box rect_box(const View& view, const Eigen::Vector3d& p0, double facing, double hu,
                             double hv) const;
  /// Image bounding box of world points (all of the image if one is behind the camera).
  [[nodiscard]] Box image_box(const View& view, const Eigen::Vector3d* points, int n) const;
  /// The image of the part of a convex plane polygon (world corners in order around it, at most four) where
  /// h.(P - centre) + h0 >= 0 and in front of the camera within the image widened by a margin: where the
  /// image can show that part.
  [[nodiscard]] ImagePolygon clip_to_view(const View& view, const Eigen::Vector3d* corners, int n,
                                          const Eigen::Vector3d& h, double h0) const;
  [[nodiscard]] int classify(const View& view, double u, double v) const;
  /// classify() for the W + 1 corners of image row y, by intervals: a plane rectangle and a circle on it
  /// each cover one interval of a row, found in closed form; where an occluder may be seen (any part of it
  /// in front of the board's plane, or a part beyond it that reaches past the board's interval) or the board
  /// reaches below the floor, by segments.
  void classify_row(const View& view, int y, std::uint8_t* row);
  /// classify() along one image row v, by segments: every test classify() makes is linear in u (the planes'
  /// half-planes, their depth order and the floor's) or quadratic (circles), so between the roots, widened by
  /// bands far beyond rounding, every point gets the same class and one classify() call stands for a
  /// segment; points inside a band are classified one by one.
  struct Segments {
    double v = 0.0;
    std::vector<double> lo, hi;  ///< the bands, sorted and merged
    std::vector<int> cls;        ///< per gap before band i (and after the last): its class, or -1 unknown
    std::vector<std::pair<double, double>> raw;
    std::size_t cursor = 0;  ///< where the last query was (queries mostly go left to right)
    double last_u = -std::numeric_limits<double>::infinity();
  };
  void build_segments(Segments& s, double v) const;
  /// The corners x0..x1 of image row v by segments (classify_row's general path).
  void classify_by_segments(const View& view, double v, int x0, int x1, std::uint8_t* row);
  [[nodiscard]] int segment_class(const View& view, Segments& s, double u) const;
  /// Where sub-row j of n of pixel row y is inside circle i, along u: the quadratic of circle_coverage solved
  /// once per sub-row (it does not depend on x), so that the pixels of a row share it.
  struct CircleSpan {
    double lo = 0.0, hi = 0.0;  ///< kInside: [lo, hi]; kOutside: outside it; kConstant: lo is the fraction
    std::uint8_t kind = 0;
  };
  [[nodiscard]] CircleSpan circle_span(int y, int j, std::size_t i, int n) const;
  [[nodiscard]] static double span_length(const CircleSpan& s, int x);
  /// Fraction of pixel (x, y) inside circle i of the board, by n exact sub-row spans.
  [[nodiscard]] double circle_coverage(int x, int y, std::size_t i, int n) const;
  /// The spans of one circle on one pixel row (as intervals whose overlap is the fraction, or 1 minus it),
  /// and where they make the fraction exactly 1 or 0.
  struct CircleRow {
    int y = -1;
    bool regular = false;                 ///< every span kInside or an empty kConstant
    double full_lo = 0.0, full_hi = 0.0;  ///< [x, x + 1] within it: inside every span (all kInside)
    double hull_lo = 0.0, hull_hi = 0.0;  ///< [x, x + 1] outside it: outside every span
    std::vector<double> lo, hi, length;   ///< per sub-row; length is scratch
    std::vector<double> outside;          ///< per sub-row: 1 where the fraction is 1 - overlap
  };
  /// The row-independent part of circle i's quadratic in the current view (see circle_span).
  struct CircleForm {
    double p1 = 0.0, q1 = 0.0, A = 0.0;
  };
  /// circle_coverage() with the spans of row y kept across the pixels of the row.
  [[nodiscard]] double cached_circle_coverage(int x, int y, std::size_t i);

  /// The sub-rows of an n x n supersampled pixel row: their v, background (wall or floor) and the board's
  /// five half-plane constraints along u (residual alpha + beta u > 0: outside), each with a tolerance far
  /// above rounding; inside the tolerance a sample falls back to classify().
  struct SubRow {
    double v = 0.0;
    int background = kWall;
    bool board = false;  ///< v within the board's image box
    double alpha[5] = {}, beta[5] = {}, tol[5] = {};
  };
  struct SubRows {
    int y = -1;
    int floor_rows = 0;  ///< sub-rows below the horizon
    /// Over a whole pixel x the residual k lies within [low[k] + beta[k] x, high[k] + beta[k] x] (its
    /// extremes at the four outer samples) and decides robustly beyond tol[k].
    double low[5] = {}, high[5] = {}, beta[5] = {}, tol[5] = {};
    std::vector<SubRow> rows;
  };
  void prepare_sub_rows(SubRows& s, int y, int n) const;
  /// Mean colour of pixel (x, y) over its n x n samples, equal to summing classify() at every sample.
  [[nodiscard]] Eigen::Vector3f supersample(const View& view, int x, int y, int n);
  /// The sum of the n x n samples' colours by classify()'s segments of each sub-row (kept for the row).
  [[nodiscard]] Eigen::Vector3f segmented_sum(const View& view, int x, int y, int n);
  /// Sub-row by sub-row, the samples on the background (wall, floor) and on the board, testing only the
  /// board constraints the whole pixel left undecided (`inside`, `outside`: bit k decided); the colours of
  /// the samples on anything else into `sum`.
  void count_sub_rows(const View& view, const SubRows& s, int x, int n, int inside, int outside,
                      int (&background)[2], int& board, Eigen::Vector3f& sum) const;
  /// Class of sub-row sample u from the board constraints, or -1 when a constraint is within tolerance.
  [[nodiscard]] int robust_class(const SubRow& r, double u) const;
  /// Level of every pixel of row y from its corners: 0 uniform, 1 an edge, 2 an edge touching a circle.
  /// Returns whether any pixel is an edge.
  bool edge_levels(int y, std::uint8_t* out) const;
  /// The colour of every pixel of row y into row_colour_, from the dilated levels (nullptr: all uniform).
  void colour_row(const View& view, int y, const std::uint8_t* level);
  /// The occluder parts and circle boxes reaching into row y: row_occluders_, row_near_occluders_,
  /// row_circles_.
  void collect_row_boxes(int y);
  /// Pixels [x0, x1) of the row take the colour of class cls; pixels already showing it are left alone.
  void fill_run(int x0, int x1, std::uint8_t cls);

 public:
  /// The same fraction by brute-force n x n point sampling, for tests of circle_coverage.
  [[nodiscard]] double sampled_circle_coverage(const Eigen::Vector3d& pose, Eye eye, int x, int y,
                                               std::size_t i, int n);
  [[nodiscard]] double exact_circle_coverage(const Eigen::Vector3d& pose, Eye eye, int x, int y,
                                             std::size_t i, int n);
  /// The surface class (kWall, kFloor, ...) seen through image point (u, v).
  [[nodiscard]] int surface_at(const Eigen::Vector3d& pose, Eye eye, double u, double v);
  /// The surface class of every pixel corner ((W + 1) x (H + 1), row-major), by rows (reference = false,
  /// what render uses) or by classify() at each corner (reference = true), for tests of classify_row.
  [[nodiscard]] std::vector<std::uint8_t> corner_classes(const Eigen::Vector3d& pose, Eye eye,
                                                         bool reference);

 private:
  StereoCameraConfig config_;
  std::vector<Eigen::Vector3f> class_colour_;  ///< per surface class
  std::vector<float> class_run_;               ///< per class: its colour repeated over kRunPixels pixels
  std::vector<Quad> quads_;                    ///< per view: board first, then occluders
  std::vector<Box> circle_boxes_;              ///< per view
  std::vector<std::uint8_t> corner_class_;
  /// Edge levels of three pixel rows (a ring), then their vertical maximum and the dilated row.
  std::vector<std::uint8_t> level_rows_;
  std::vector<float> row_colour_, channel_gain_;
  /// What row_colour_ holds per pixel: the class filled in, or kComputedTag. Consecutive rows are mostly the
  /// same, so a uniform run rewrites only the pixels that changed.
  std::vector<std::uint8_t> colour_tag_;
  static constexpr std::uint8_t kComputedTag = 255;
  std::vector<float> noise_table_;  ///< Gaussian samples already scaled by noise_std
  bool noisy_ = false;
  bool board_over_floor_ = true;  ///< the board never reaches below the floor, which cannot then hide it
  std::vector<CircleRow> circle_rows_;    ///< per circle
  std::vector<CircleForm> circle_forms_;  ///< per circle, per view
  /// The boxes of the occluder parts (Quad::near, Quad::far) reaching the pixel row being coloured, and
  /// where on it the near parts, which can hide the board, are (their images' u ranges over the row).
  std::vector<const Box*> row_occluders_;
  std::vector<std::pair<double, double>> row_near_occluders_;
  std::vector<std::size_t> row_circles_;  ///< circles whose box reaches it
  SubRows edge_sub_rows_, circle_sub_rows_;
  Segments row_segments_;
  double view_height_ = 0.0;              ///< of the current view's optical centre
  int segment_row_ = -1, segment_n_ = 0;  ///< the pixel row and n of segment_sub_rows_
  std::vector<Segments> segment_sub_rows_;
  detail::RowScratch row_scratch_;
  detail::SimdLevel simd_level_ = detail::SimdLevel::kPortable;
  std::uint64_t rng_state_ = 0;
  std::unique_ptr<LensStage> lens_;  ///< null unless config_.lens is active
};

}  // namespace diffbot::sim
