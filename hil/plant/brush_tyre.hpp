#pragma once
// The brush tyre's lateral force (Fiala's closed form; Pacejka, "Tire and Vehicle Dynamics",
// 3rd ed. 2012, section 3.2.2): linear in the slip angle's tangent with the cornering stiffness
// at small slip, saturating at friction times load once the whole contact patch slides.

namespace hitch::hil {

// The force's magnitude along the slip direction (same sign as tan_alpha), in N; 0 without load.
double brush_lateral_force_n(double tan_alpha, double cornering_stiffness_n_per_rad, double friction,
                             double load_n) noexcept;

}  // namespace hitch::hil
