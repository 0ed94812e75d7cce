#pragma once
// How uncertain an antenna's estimated position becomes while the estimator predicts without
// its fixes (dead reckoning through a GPS dropout): it starts from the estimate's drms at the
// last accepted fix and grows with the distance driven since, by the errors the model cannot
// see from the encoders and the steering and hitch sensors:
//  - along the track, a speed-scale error (an unmodelled change of the longitudinal slip mu:
//    the scenarios' slip patches change it by 0.1, encoder scale a few per cent): f d;
//  - across it, the heading error at the fix (the estimate's yaw sigma) carried over d, and a
//    curvature error (side slip kappa misjudged in a curve) that bends the track: k d^2 / 2.
// drms = sqrt(drms_fix^2 + (f d)^2 + (sigma_yaw d)^2 + (k d^2 / 2)^2). The estimator reports
// the larger of this and its window covariance's drms, so the uncertainty only grows while it
// predicts, and the supervisor stops before 3 drms passes half the corridor.
namespace hitch::nmhe {

struct DeadReckoningErrors {
  double speed_scale_fraction = 0.06;     // f: 1 sigma of the unmodelled speed-scale error
  double curvature_per_m = 0.004;         // k [1/m]: 1 sigma of the unmodelled curvature
};

class PositionUncertainty;

// The drms to report for one antenna at a publish: a fix accepted now restarts the prediction
// (and the covariance's drms stands); without one it grows over `step_m` more.
double reported_drms(PositionUncertainty& u, bool fix_now, double covariance_drms_m, double yaw_std_rad,
                     double step_m, const DeadReckoningErrors& errors) noexcept;

class PositionUncertainty {
 public:
  // An accepted fix: the prediction restarts from the estimate's drms and yaw sigma.
  void fixed(double drms_m, double yaw_std_rad) noexcept;
  // The estimator predicted over `distance_m` more (|v| mu dt) without this antenna's fix.
  void predict(double distance_m) noexcept;
  double drms_m(const DeadReckoningErrors& errors) const noexcept;
  double distance_m() const noexcept { return distance_m_; }

 private:
  double fix_drms_m_ = 0.0;
  double yaw_std_rad_ = 0.0;
  double distance_m_ = 0.0;
};

}  // namespace hitch::nmhe
