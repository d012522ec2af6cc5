#pragma once
// Stealthy co-orbital jamming game (the paper's section on D-PDGNEPs).
//
// A target T receives a ground-station command; a jammer J interferes. With
// boresights b_T, b_J from the bodies' attitudes and unit lines of sight
// l_TG (target to station), l_JT, l_TJ, the pointing cosines are
// c_Tg = b_T.l_TG, c_JT = b_J.l_JT, c_TJ = b_T.l_TJ, and
//   SINR = sigma_r g_T(c_Tg) / (1 + sigma_r (d_eq^2 / d_eps^2) g_J(c_JT) g_T(c_TJ)),
// with g(c) = g_min + (1 - g_min) exp(-beta (1 - c)) and the smoothed range
// d_eps^2 = d^2 + eps^2. The jammer's detection intensity grows at
//   Lambda' = rate_ref d_ref^2 g_J(c_JT) / d_eps^2            (RF intercept)
//           + k_thr (sqrt(|a_J|^2 + eps_a^2) - eps_a)          (thruster),
// where rate_ref is the RF intercept rate at range d_ref with the jammer's
// boresight on the target (rate_ref d_ref^2 = k_det kappa_J G_J), and the
// bound Lambda(T) <= -ln(1 - P_bar) keeps P_det = 1 - exp(-Lambda) below P_bar.
// Both players are spacecraft: state [r_DC_H, v_DC_H, sigma_BN, omega_BN_B],
// control [thrust_H, torque_B].
#include <memory>

#include "wolf/game/autodiff_terms.hpp"
#include "wolf/game/game.hpp"
#include "wolf/game/space_geometry.hpp"

namespace wolf {

struct JammingParameters {
  int target = 0, jammer = 1;  // player indices
  Eigen::Vector3d target_boresight_B = Eigen::Vector3d::UnitX();
  Eigen::Vector3d jammer_boresight_B = Eigen::Vector3d::UnitX();
  double g_min = 0.01;
  double target_beta = 0.0;  // from the half-power beam widths (gain_beta)
  double jammer_beta = 0.0;
  double sigma_r = 100.0;  // unjammed S0 / N0 (linear)
  double d_eq_m = 200.0;
  double d_eps_m = 1.0;
  double rf_rate_at_ref_per_s = 0.0;
  double rf_ref_range_m = 100.0;
  double thruster_rate_per_m_s2_s = 0.0;  // k_thr [1 / (m/s^2 s)]
  double eps_accel_m_s2 = 1e-4;
  double jammer_mass_kg = 100.0;
  double detection_bound = 0.1;  // P_bar
};

class JammingModel {
 public:
  JammingModel(const JointLayout& layout, ChiefOrbit chief, GroundStation station,
               JammingParameters params);

  template <class T>
  struct Quantities {
    T sinr, c_Tg, c_JT, c_TJ, range_m, detection_rate_per_s;
  };

  template <class T>
  Quantities<T> evaluate(double t, const Eigen::Matrix<T, Eigen::Dynamic, 1>& w) const {
    using std::sqrt;
    const ChiefState c = chief_.at(t);
    const Vec3<T> r_T = w.template segment<3>(T_.r), r_J = w.template segment<3>(J_.r);
    const Vec3<T> sigma_T = w.template segment<3>(T_.sigma);
    const Vec3<T> sigma_J = w.template segment<3>(J_.sigma);
    const Eigen::Vector3d r_G_H = c.dcm_HN * (station_.position_N(t) - c.r_CN_N);
    const Vec3<T> to_G = r_G_H.cast<T>() - r_T;
    const Vec3<T> l_TG = to_G / to_G.norm();
    const Vec3<T> d_TJ = r_J - r_T;
    const T d2 = d_TJ.squaredNorm();
    const T d_eps2 = d2 + p_.d_eps_m * p_.d_eps_m;
    // The unit line of sight (the paper's): only a guard far below any range
    // keeps it finite at d = 0, where the keep-out never lets the players be.
    // (Dividing by d_eps instead tilted every cosine by eps^2 / (2 d^2):
    // 1.25e-3 at the 20 m keep-out.)
    constexpr double kLineOfSightGuard_m = 1e-6;
    const Vec3<T> l_TJ = d_TJ / sqrt(d2 + kLineOfSightGuard_m * kLineOfSightGuard_m);
    const Vec3<T> b_T = body_axis_H<T>(c.dcm_HN, sigma_T, p_.target_boresight_B);
    const Vec3<T> b_J = body_axis_H<T>(c.dcm_HN, sigma_J, p_.jammer_boresight_B);
    Quantities<T> q;
    q.c_Tg = b_T.dot(l_TG);
    q.c_TJ = b_T.dot(l_TJ);
    q.c_JT = -b_J.dot(l_TJ);
    q.range_m = sqrt(d2);
    const T g_Tg = antenna_gain(q.c_Tg, p_.g_min, p_.target_beta);
    const T g_TJ = antenna_gain(q.c_TJ, p_.g_min, p_.target_beta);
    const T g_JT = antenna_gain(q.c_JT, p_.g_min, p_.jammer_beta);
    q.sinr =
        p_.sigma_r * g_Tg / (1.0 + p_.sigma_r * (p_.d_eq_m * p_.d_eq_m / d_eps2) * g_JT * g_TJ);
    const Vec3<T> accel = w.template segment<3>(J_.thrust) / p_.jammer_mass_kg;
    q.detection_rate_per_s =
        p_.rf_rate_at_ref_per_s * p_.rf_ref_range_m * p_.rf_ref_range_m * g_JT / d_eps2 +
        p_.thruster_rate_per_m_s2_s * smooth_norm(accel, p_.eps_accel_m_s2);
    return q;
  }

  // Stage indices evaluate reads: both positions and MRPs, the jammer's thrust.
  std::vector<int> inputs() const;
  const JammingParameters& parameters() const { return p_; }
  const GroundStation& station() const { return station_; }
  // -ln(1 - P_bar): the bound on the integrated detection intensity.
  double intensity_bound() const;
  // The rate's thruster term, convex in the jammer's thrust (kept exact by
  // FALCON's subproblems; Constraint::convex_terms).
  Constraint::SmoothNormTerm thruster_rate_term() const;

 private:
  ChiefOrbit chief_;
  GroundStation station_;
  JammingParameters p_;
  SpacecraftStage T_, J_;  // the target and the jammer in w
};

// SINR as a stage function (the target pays -weight SINR, the jammer +weight SINR).
struct SinrStage {
  std::shared_ptr<const JammingModel> model;
  template <class T>
  T operator()(double t, const Eigen::Matrix<T, Eigen::Dynamic, 1>& w) const {
    return model->evaluate(t, w).sinr;
  }
  std::vector<int> inputs() const { return model->inputs(); }
};

// Detection-intensity rate, for the jammer's integral constraint.
struct DetectionRate {
  static constexpr int kDim = 1;
  std::shared_ptr<const JammingModel> model;
  template <class T>
  void operator()(double t, const Eigen::Matrix<T, Eigen::Dynamic, 1>& w,
                  Eigen::Matrix<T, Eigen::Dynamic, 1>& c) const {
    c(0) = model->evaluate(t, w).detection_rate_per_s;
  }
  std::vector<int> inputs() const { return model->inputs(); }
};

}  // namespace wolf
