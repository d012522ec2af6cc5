#pragma once
// Sun-blocking game (the paper's section on D-PDGNEPs).
//
// A blocker B carries an opaque disk (radius R_B, normal n_B from its
// attitude); a target T has two equal solar wings. For a panel point p and
// the solar rays s_m (a fixed quadrature {xi_m, w_m} of the solar disk of
// angular radius rho_sun, weights summing to 1), the smoothed ray-disk
// intersection is
//   lambda_m = [n_B'(r_B - p)] (n_B's_m) / ((n_B's_m)^2 + eps_ray^2),
//   x_m = p + lambda_m s_m,
//   b_m = sig(lambda_m / delta_lambda) sig((R_B^2 - |x_m - r_B|^2) / delta_R^2),
//   kappa(p) = sum_m w_m b_m.
// Reading of the paper taken here: kappa_plus / kappa_minus are the area
// averages of kappa over each wing (each in [0, 1], midpoint quadrature), and
// A_p in the power law is the area of ONE wing, so full shadow gives zero:
//   P_gen = eta S h(n_arr's) A_wing (2 - kappa_plus - kappa_minus),
//   h(c) = (c + sqrt(c^2 + eps_c^2)) / 2,  n_arr = R_T e_x,
//   P_net = P_gen - P_bus - P_thr,  P_thr = P_thr_max |F_T|_eps / F_max.
// Wings lie in the target's body y-z plane: the plus wing spans
// y in [y_in, y_in + L], the minus wing y in [-y_in - L, -y_in], z in [-W/2, W/2].
#include <memory>
#include <vector>

#include "wolf/game/autodiff_terms.hpp"
#include "wolf/game/space_geometry.hpp"

namespace wolf {

struct SunBlockingParameters {
  int blocker = 0, target = 1;                       // player indices
  Eigen::Vector3d sun_N = Eigen::Vector3d::UnitX();  // unit, toward the Sun
  Eigen::Vector3d disk_normal_B = Eigen::Vector3d::UnitX();
  double disk_radius_m = 2.0;
  double sun_angular_radius_rad = 4.65e-3;
  int sun_rings = 2;  // solar-disk quadrature: 1 + 6 + 12 + ... points
  double eps_ray = 1e-3;
  double delta_lambda_m = 0.5;
  double delta_R_m = 0.5;
  double wing_inner_m = 0.5, wing_length_m = 2.0, wing_width_m = 1.0;
  int wing_points_y = 3, wing_points_z = 2;
  double efficiency = 0.3;
  double irradiance_W_m2 = 1361.0;
  double eps_cos = 0.05;
  double bus_power_W = 150.0;
  double thrust_power_max_W = 100.0;
  double target_thrust_max_N = 1.0;
  double eps_thrust_N = 1e-3;
};

struct SunQuadrature {
  std::vector<Eigen::Vector2d> points;  // in the unit disk (1 = the solar limb)
  std::vector<double> weights;          // sum to 1 (area fractions)
};
// Centre point plus `rings` rings of 6 j points at the ring mid-radii, each
// point weighted by its share of the ring's area.
SunQuadrature solar_disk_quadrature(int rings);

class SunBlockingModel {
 public:
  SunBlockingModel(const JointLayout& layout, ChiefOrbit chief, SunBlockingParameters params);

  template <class T>
  struct Quantities {
    T kappa_plus, kappa_minus, panel_gain, p_gen_W, p_net_W;
  };

  // Occlusion kappa(p) of a point p (H frame) by the blocker's disk.
  template <class T>
  T occlusion(const Vec3<T>& p, const Vec3<T>& r_B, const Vec3<T>& n_B,
              const std::vector<Eigen::Vector3d>& rays) const {
    T kappa(0.0);
    const double R2 = p_.disk_radius_m * p_.disk_radius_m;
    const double dR2 = p_.delta_R_m * p_.delta_R_m;
    for (std::size_t m = 0; m < rays.size(); ++m) {
      const Vec3<T> s = rays[m].cast<T>();
      const T ns = n_B.dot(s);
      const T lambda = n_B.dot(r_B - p) * ns / (ns * ns + p_.eps_ray * p_.eps_ray);
      const Vec3<T> x = p + lambda * s;
      kappa += quadrature_.weights[m] * sigmoid<T>(lambda / p_.delta_lambda_m) *
               sigmoid<T>((R2 - (x - r_B).squaredNorm()) / dR2);
    }
    return kappa;
  }

  // Solar rays s_m in H at time t, into `rays` (its storage kept between calls).
  void rays_H(double t, std::vector<Eigen::Vector3d>& rays) const;

  // The planner's thrust power uses a smoothed |F| (differentiable at zero
  // thrust); the truth's battery and metrics use |F| itself.
  enum class ThrustNorm { kSmoothed, kExact };

  template <class T>
  Quantities<T> evaluate(double t, const Eigen::Matrix<T, Eigen::Dynamic, 1>& w,
                         ThrustNorm thrust_norm = ThrustNorm::kSmoothed) const {
    const ChiefState c = chief_.at(t);
    std::vector<Eigen::Vector3d>& rays = rays_;
    rays_H(t, rays);
    const Eigen::Vector3d s_H = c.dcm_HN * p_.sun_N;
    const Vec3<T> r_B = w.template segment<3>(B_.r), r_T = w.template segment<3>(T_.r);
    const Vec3<T> n_B =
        body_axis_H<T>(c.dcm_HN, Vec3<T>(w.template segment<3>(B_.sigma)), p_.disk_normal_B);
    const Eigen::Matrix<T, 3, 3> dcm_HB =
        c.dcm_HN.cast<T>() * mrp::dcm_BN<T>(Vec3<T>(w.template segment<3>(T_.sigma))).transpose();
    Quantities<T> q;
    q.kappa_plus = T(0.0);
    q.kappa_minus = T(0.0);
    for (const auto& qp : wing_points_) {
      const Vec3<T> plus = r_T + dcm_HB * Eigen::Vector3d(0.0, qp.x(), qp.y()).cast<T>();
      const Vec3<T> minus = r_T + dcm_HB * Eigen::Vector3d(0.0, -qp.x(), qp.y()).cast<T>();
      q.kappa_plus += occlusion<T>(plus, r_B, n_B, rays);
      q.kappa_minus += occlusion<T>(minus, r_B, n_B, rays);
    }
    q.kappa_plus /= static_cast<double>(wing_points_.size());
    q.kappa_minus /= static_cast<double>(wing_points_.size());
    const Vec3<T> n_arr = dcm_HB.col(0);
    q.panel_gain = smooth_positive<T>(n_arr.dot(s_H.cast<T>()), p_.eps_cos);
    q.p_gen_W = p_.efficiency * p_.irradiance_W_m2 * q.panel_gain * wing_area() *
                (2.0 - q.kappa_plus - q.kappa_minus);
    const Vec3<T> thrust = w.template segment<3>(T_.thrust);
    const T thrust_N =
        thrust_norm == ThrustNorm::kExact ? thrust.norm() : smooth_norm(thrust, p_.eps_thrust_N);
    const T p_thr = p_.thrust_power_max_W * thrust_N / p_.target_thrust_max_N;
    q.p_net_W = q.p_gen_W - p_.bus_power_W - p_thr;
    return q;
  }

  // Stage indices evaluate reads: both positions and MRPs, the target's thrust.
  std::vector<int> inputs() const;
  double wing_area() const { return p_.wing_length_m * p_.wing_width_m; }
  const SunBlockingParameters& parameters() const { return p_; }
  const SunQuadrature& quadrature() const { return quadrature_; }

 private:
  ChiefOrbit chief_;
  SunBlockingParameters p_;
  SunQuadrature quadrature_;
  std::vector<Eigen::Vector2d> wing_points_;  // (y, z) of the plus wing's midpoints
  SpacecraftStage B_, T_;                     // the blocker and the target in w
  // evaluate's rays, kept so that it allocates nothing after its first call
  // (a game is evaluated by one thread at a time).
  mutable std::vector<Eigen::Vector3d> rays_;
};

// Net power of the target as a stage function (target pays -weight P_net,
// the blocker +weight P_net).
struct NetPowerStage {
  std::shared_ptr<const SunBlockingModel> model;
  template <class T>
  T operator()(double t, const Eigen::Matrix<T, Eigen::Dynamic, 1>& w) const {
    return model->evaluate(t, w).p_net_W;
  }
  std::vector<int> inputs() const { return model->inputs(); }
};

}  // namespace wolf
