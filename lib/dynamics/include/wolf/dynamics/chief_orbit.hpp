#pragma once
// Keplerian chief orbit and the Hill frame attached to it.
//
// Hill frame H: x radial (chief position direction), y along-track
// (completes the triad), z orbit normal (angular momentum direction).
// The chief flies an unperturbed two-body orbit, circular or elliptic; its
// radius r_C, radial rate, true-latitude rate and acceleration drive the
// relative-motion equations (Schaub & Junkins, sec. 14.3).
#include <Eigen/Core>

namespace wolf {

struct KeplerElements {
  double mu_m3_s2 = 3.986004418e14;  // gravitational parameter of the Earth
  double semi_major_axis_m = 0.0;
  double eccentricity = 0.0;  // 0 <= e < 1
  double inclination_rad = 0.0;
  double raan_rad = 0.0;
  double arg_periapsis_rad = 0.0;
  double true_anomaly_rad = 0.0;  // at t = 0
};

struct ChiefState {
  double radius_m = 0.0;                                 // r_C
  double radius_rate_m_s = 0.0;                          // dr_C/dt
  double theta_dot_rad_s = 0.0;                          // true-latitude rate (orbit rate)
  double theta_ddot_rad_s2 = 0.0;                        // -2 rdot thetadot / r
  Eigen::Vector3d r_CN_N = Eigen::Vector3d::Zero();      // inertial position
  Eigen::Vector3d v_CN_N = Eigen::Vector3d::Zero();      // inertial velocity
  Eigen::Matrix3d dcm_HN = Eigen::Matrix3d::Identity();  // N components -> H components
};

class ChiefOrbit {
 public:
  // Throws std::invalid_argument on a non-elliptic or degenerate orbit.
  explicit ChiefOrbit(const KeplerElements& elements);

  const KeplerElements& elements() const { return elements_; }
  double mean_motion_rad_s() const { return mean_motion_; }
  double period_s() const;
  ChiefState at(double t_s) const;

 private:
  KeplerElements elements_;
  double mean_motion_ = 0.0;
  double semi_latus_rectum_ = 0.0;
  double mean_anomaly_at_epoch_ = 0.0;
  Eigen::Matrix3d dcm_NP_ = Eigen::Matrix3d::Identity();  // perifocal -> inertial
};

// Deputy inertial state from its Hill-frame relative state (position and
// velocity relative to the chief as seen in the rotating Hill frame).
void hill_to_inertial(const ChiefState& chief, const Eigen::Vector3d& r_DC_H,
                      const Eigen::Vector3d& v_DC_H, Eigen::Vector3d& r_DN_N,
                      Eigen::Vector3d& v_DN_N);

// Inverse of hill_to_inertial.
void inertial_to_hill(const ChiefState& chief, const Eigen::Vector3d& r_DN_N,
                      const Eigen::Vector3d& v_DN_N, Eigen::Vector3d& r_DC_H,
                      Eigen::Vector3d& v_DC_H);

}  // namespace wolf
