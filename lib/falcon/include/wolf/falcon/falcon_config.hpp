#pragma once
// The config section `falcon`: FALCON's SCvx* constants, the subproblems'
// Ipopt options and the Nash certificate. Keys and their meaning:
// configs/default.yaml.
#include "wolf/falcon/best_response_iteration.hpp"
#include "wolf/falcon/falcon_solver.hpp"
#include "wolf/io/yaml_reader.hpp"
#include "wolf/nlp/ipopt_solver.hpp"

namespace wolf {

struct FalconConfig {
  ScvxSettings scvx;
  double ipopt_tol = 1e-8;
  int ipopt_max_iter = 500;
  bool ipopt_mehrotra = false;
  double ipopt_mu_init = 0.1;
  double ipopt_warm_start_mu_init = 1e-9;
  LinearSolver ipopt_linear_solver = LinearSolver::kLdl;
  bool row_curvature = true;
  bool dynamics_curvature = false;
  bool warm_start = false;  // FalconSettings::warm_start
  double proximal_weight = 0.0;
  bool nash_certificate = true;
  double certificate_tol = 1e-8;
  // Best-response iteration after the certificate (0 rounds: none).
  BestResponseSettings best_responses;
};

FalconConfig read_falcon_config(MapReader r);

FalconSettings falcon_settings(const FalconConfig& config);
// Ipopt options of the Nash certificate (falcon.certificate_tol, falcon.ipopt_max_iter;
// MUMPS: the players' own problems are nonconvex).
IpoptOptions certificate_options(const FalconConfig& config);

}  // namespace wolf
