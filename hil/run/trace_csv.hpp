#pragma once
// trace.csv of a HIL run: a header row, then one row per control sample with the columns the
// HIL interface names (and a few more: references, tracking errors, solve status). Doubles are
// written with 17 significant digits so they round-trip. Nothing timed by a wall clock goes in,
// so the same scenario and seed give the same bytes.
#include <cstdio>
#include <string>

namespace hitch::hil {

struct TraceRow {
  double t_s = 0.0;
  const char* mode = "IDLE";
  double true_pose[6] = {0, 0, 0, 0, 0, 0};  // x_t, y_t, theta, x_i, y_i, psi
  double est_pose[6] = {0, 0, 0, 0, 0, 0};
  double est_mu = 0.0, est_kappa = 0.0, est_eta = 0.0;
  double true_mu = 0.0, true_kappa = 0.0, true_eta = 0.0;
  double v_mps = 0.0;
  double beta_rad = 0.0;
  double cmd_delta_t_rad = 0.0, cmd_delta_i_rad = 0.0;
  double delta_t_rad = 0.0, delta_i_rad = 0.0;
  double ref_delta_t_rad = 0.0, ref_delta_i_rad = 0.0;
  double error_tractor_m = 0.0, error_trailer_m = 0.0;
  const char* segment_tractor = "straight";
  const char* segment_trailer = "straight";
  const char* solve_status = "success";
  // The estimator's own position uncertainty (drms) of each antenna: 3 drms should cover the
  // true position, also while it dead-reckons through a GPS dropout.
  double est_drms_t_m = 0.0, est_drms_i_m = 0.0;
  // The estimator's standard deviations of the slips (its 2-sigma interval is est +- 2 std).
  double est_mu_std = 0.0, est_kappa_std = 0.0, est_eta_std = 0.0;
  // The dynamic plant's lateral drawbar force on the tractor (hil::PlantState), 0 on the kinematic.
  double true_drawbar_lateral_n = 0.0;
};

class TraceCsv {
 public:
  // Opens (truncates) the file and writes the header; ok() is false when it could not.
  explicit TraceCsv(const std::string& path);
  ~TraceCsv();
  TraceCsv(const TraceCsv&) = delete;
  TraceCsv& operator=(const TraceCsv&) = delete;

  bool ok() const noexcept { return file_ != nullptr && !failed_; }
  void write(const TraceRow& row) noexcept;
  // Flushes and closes; false when any write failed.
  bool close() noexcept;

 private:
  std::FILE* file_ = nullptr;
  bool failed_ = false;
};

}  // namespace hitch::hil
