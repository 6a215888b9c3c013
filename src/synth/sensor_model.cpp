#include "sensor_model.h"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <numbers>

namespace c2c::synth::detail {

namespace {

// A smooth random field over the image (coordinates in [-1, 1]) of unit rms: a few cosines of
// at most 1.5 cycles across the image, as a calibration error bends a whole depth map.
class Warp {
 public:
  explicit Warp(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> freq(-0.75, 0.75), phase(0, 2 * std::numbers::pi);
    for (Wave& w : waves_) w = {freq(rng), freq(rng), phase(rng)};
  }
  double operator()(double x, double y) const {
    double v = 0;
    for (const Wave& w : waves_) v += std::cos(std::numbers::pi * (w.fx * x + w.fy * y) + w.phase);
    return v * std::sqrt(2.0 / kWaves);  // each cosine has variance 1/2
  }

 private:
  static constexpr int kWaves = 4;
  struct Wave {
    double fx, fy, phase;
  };
  std::array<Wave, kWaves> waves_{};
};

double depth_of(const ViewImage& im, const Eigen::Vector3d& p) {
  return (p - im.eye).dot(im.forward);
}

// The foreground side of every depth jump (a 4-neighbour over ten pixel footprints deeper: no
// surface the scanner returns from is that oblique) mixes with its background, with probability
// `share`: a return part way between the two, on neither.
void mix_depth_jumps(ViewImage& im, double share, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0, 1);
  const std::vector<std::optional<Return>> exact = im.pixels;
  // A pixel's footprint per unit of depth, across the columns and down the rows.
  const double across = 2 * im.half_fov / im.width, down = 2 * im.half_fov / im.height;
  for (int row = 0; row < im.height; ++row)
    for (int col = 0; col < im.width; ++col) {
      const auto& p = exact[row * im.width + col];
      if (!p) continue;
      const double z = depth_of(im, p->point);
      double behind = 0;  // the deepest neighbour across a jump
      const int dr[] = {-1, 1, 0, 0}, dc[] = {0, 0, -1, 1};
      for (int k = 0; k < 4; ++k) {
        const int r = row + dr[k], c = col + dc[k];
        if (r < 0 || c < 0 || r >= im.height || c >= im.width) continue;
        const auto& q = exact[r * im.width + c];
        if (!q) continue;
        const double zq = depth_of(im, q->point);
        if (zq - z > 10 * (dr[k] ? down : across) * z) behind = std::max(behind, zq);
      }
      if (behind == 0 || u01(rng) >= share) continue;
      const double t = 0.1 + 0.8 * u01(rng);
      Return& m = *im.pixels[row * im.width + col];
      const Eigen::Vector3d ray = (m.point - im.eye).normalized();
      m.point += ray * ((behind - z) * t / ray.dot(im.forward));
      m.normal = -ray;
      m.face = -1;
    }
}

// Unit-variance noise over the image, `share` of its variance correlated over a window of
// (2 radius + 1)^2 pixels (the block a structured-light camera matches to find a disparity, so
// that neighbouring pixels err together) and the rest white.
std::vector<double> correlated_noise(int width, int height, double share, int radius,
                                     std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0, 1);
  std::vector<double> white(std::size_t(width) * height), block(white.size());
  for (double& w : white) w = noise(rng);
  for (double& w : block) w = noise(rng);
  // Box sums, rows then columns; a window cut by the image border is renormalised.
  std::vector<double> rows(block.size());
  for (int r = 0; r < height; ++r)
    for (int c = 0; c < width; ++c) {
      double sum = 0;
      for (int k = std::max(0, c - radius); k <= std::min(width - 1, c + radius); ++k)
        sum += block[r * width + k];
      rows[r * width + c] = sum;
    }
  std::vector<double> out(block.size());
  for (int r = 0; r < height; ++r)
    for (int c = 0; c < width; ++c) {
      double sum = 0;
      const int r0 = std::max(0, r - radius), r1 = std::min(height - 1, r + radius);
      for (int k = r0; k <= r1; ++k) sum += rows[k * width + c];
      const int cols = std::min(width - 1, c + radius) - std::max(0, c - radius) + 1;
      const double smooth = sum / std::sqrt(double(cols) * (r1 - r0 + 1));
      out[r * width + c] = std::sqrt(1 - share) * white[r * width + c] + std::sqrt(share) * smooth;
    }
  return out;
}

}  // namespace

Eigen::Vector3d ViewImage::ray(int row, int col) const {
  const Eigen::Vector3d up_hint =
      std::abs(forward.z()) > 0.99 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d right = forward.cross(up_hint).normalized();
  const Eigen::Vector3d down = forward.cross(right);
  const double sx = (2.0 * (col + 0.5) / width - 1) * half_fov;
  const double sy = (2.0 * (row + 0.5) / height - 1) * half_fov;
  return (forward + sx * right + sy * down).normalized();
}

void apply_ideal(ViewImage& im, double sigma, std::mt19937_64& rng,
                 std::normal_distribution<double>& unit) {
  if (!(sigma > 0)) return;
  for (int i = 0; i < im.width * im.height; ++i)
    if (auto& p = im.pixels[i]) p->point += sigma * unit(rng) * im.ray(i / im.width, i % im.width);
}

void apply_depth_camera(ViewImage& im, double sigma, const ScannerOptions& options,
                        std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0, 1);
  // Drop-outs: certain past max_incidence (the caster's cut), none 20 degrees before it.
  const double hard = options.max_incidence_deg * std::numbers::pi / 180;
  const double soft = std::max(0.0, hard - 20 * std::numbers::pi / 180);
  for (auto& p : im.pixels)
    if (p) {
      const double angle = std::acos(std::clamp(p->cos_incidence, -1.0, 1.0));
      if (angle > soft && u01(rng) < (angle - soft) / (hard - soft)) p.reset();
    }
  mix_depth_jumps(im, options.mixed_pixels, rng);
  if (!(sigma > 0)) return;
  // Disparity in quantisation steps: u = z0^2 / (q0 z), q0 the step at the centre's depth z0,
  // so that a step is q0 (z / z0)^2 deep and noise of sigma_u steps is sigma (z / z0)^2 deep.
  const double z0 = im.centre_depth, q0 = 2 * sigma, sigma_u = sigma / q0;
  const Warp warp(rng);
  const std::vector<double> noise_u =
      correlated_noise(im.width, im.height, options.correlated, 3, rng);
  for (int row = 0; row < im.height; ++row)
    for (int col = 0; col < im.width; ++col) {
      auto& p = im.pixels[row * im.width + col];
      if (!p) continue;
      const double x = 2.0 * (col + 0.5) / im.width - 1, y = 2.0 * (row + 0.5) / im.height - 1;
      const Eigen::Vector3d ray = (p->point - im.eye).normalized();
      const double z = depth_of(im, p->point);
      const double u = z0 * z0 / (q0 * z) +
                       sigma_u * (noise_u[row * im.width + col] + options.warp * warp(x, y));
      const double measured = z0 * z0 / (q0 * std::max(1.0, std::round(u)));
      p->point = im.eye + ray * (measured / ray.dot(im.forward));
    }
}

}  // namespace c2c::synth::detail
