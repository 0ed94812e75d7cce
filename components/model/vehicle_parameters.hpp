#pragma once
// Geometry, exogenous signals and slip parameters of the tractor-trailer of Kayacan et al. 2014
// (section 2), and the layout of the parameter vector every model view takes.
namespace hitch::model {

struct VehicleGeometry {
  double tractor_wheelbase_m = 1.4;   // L_t: front to rear axle
  double trailer_length_m = 1.3;      // L_i: RJ2 to the trailer axle
  double drawbar_length_m = 1.1;      // l: RJ1 to RJ2
  double drawbar_lateral_m = 0.20;    // limits the trailer's lateral correction (about 0.105 m)
};

// Position of each entry in the parameter vector p of the models. The first five are common
// to every view; a subsystem view appends the other subsystem's input as an exogenous signal.
enum ParameterIndex : int {
  kSpeed = 0,        // v, longitudinal speed [m/s], measured
  kHitchAngle = 1,   // beta, hitch angle at RJ1 [rad], measured
  kLongitudinalSlip = 2,  // mu, in [0.25, 1]
  kTractorSideSlip = 3,   // kappa, in [0.25, 1]
  kTrailerSideSlip = 4,   // eta, in [0.25, 1]
  kHeldInput = 5,         // the other subsystem's steering [rad], in the views that hold it
};

inline constexpr int kCommonParameters = 5;

// Paper eq. (12): the slip parameters' admissible range.
inline constexpr double kSlipMin = 0.25;
inline constexpr double kSlipMax = 1.0;

}  // namespace hitch::model
