#include "hil/run/trace_csv.hpp"

namespace hitch::hil {

namespace {
constexpr const char* kHeader =
    "t_s,mode,true_x_t_m,true_y_t_m,true_theta_rad,true_x_i_m,true_y_i_m,true_psi_rad,"
    "est_x_t_m,est_y_t_m,est_theta_rad,est_x_i_m,est_y_i_m,est_psi_rad,est_mu,est_kappa,est_eta,"
    "true_mu,true_kappa,true_eta,v_mps,beta_rad,cmd_delta_t_rad,cmd_delta_i_rad,delta_t_rad,delta_i_rad,"
    "ref_delta_t_rad,ref_delta_i_rad,error_tractor_m,error_trailer_m,segment_tractor,segment_trailer,"
    "solve_status,est_drms_t_m,est_drms_i_m,est_mu_std,est_kappa_std,est_eta_std,true_drawbar_lateral_n\n";
}  // namespace

TraceCsv::TraceCsv(const std::string& path) : file_(std::fopen(path.c_str(), "w")) {
  if (file_ && std::fputs(kHeader, file_) < 0) failed_ = true;
}

TraceCsv::~TraceCsv() { close(); }

void TraceCsv::write(const TraceRow& r) noexcept {
  if (!file_) return;
  const int n = std::fprintf(
      file_,
      "%.17g,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
      "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%s,%s,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
      r.t_s, r.mode, r.true_pose[0], r.true_pose[1], r.true_pose[2], r.true_pose[3], r.true_pose[4], r.true_pose[5],
      r.est_pose[0], r.est_pose[1], r.est_pose[2], r.est_pose[3], r.est_pose[4], r.est_pose[5], r.est_mu,
      r.est_kappa, r.est_eta, r.true_mu, r.true_kappa, r.true_eta, r.v_mps, r.beta_rad, r.cmd_delta_t_rad,
      r.cmd_delta_i_rad, r.delta_t_rad, r.delta_i_rad, r.ref_delta_t_rad, r.ref_delta_i_rad, r.error_tractor_m,
      r.error_trailer_m, r.segment_tractor, r.segment_trailer, r.solve_status, r.est_drms_t_m, r.est_drms_i_m,
      r.est_mu_std, r.est_kappa_std, r.est_eta_std, r.true_drawbar_lateral_n);
  if (n < 0) failed_ = true;
}

bool TraceCsv::close() noexcept {
  if (!file_) return false;
  if (std::fclose(file_) != 0) failed_ = true;
  file_ = nullptr;
  return !failed_;
}

}  // namespace hitch::hil
