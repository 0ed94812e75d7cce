#!/usr/bin/python3
"""How well a drawbar-force model follows the dynamic plant's lateral drawbar force on the tractor.

Reads a run's trace.csv (`hitch hil run ... --out DIR`, dynamic plant) and compares the trace's
`true_drawbar_lateral_n` with five predictions of it, on the samples in a controller mode after
settle (t > --from-s, speed > 0.5 m/s):

  model, quasi-static   the coupled tractor model's force (components/model/coupled_tractor_model.hpp)
                        from what the controller knows: eq. (1)'s trailer yaw rate at the estimated
                        hitch angle (theta - psi) and the measured steering angles with the estimated slips,
                        F = -m_c mu v psi'_kin + R sin(beta)
  model + yaw accel.    the same with the pin's share of the trailer's yaw acceleration, taken as
                        the time derivative of that eq. (1) yaw rate, F - J_c d(psi'_kin)/dt
  model, lagged yaw     the coupled tractor's F_a (components/nmpc/coupled_tractor_problem.hpp): the
                        trailer's yaw rate a first-order lag of eq. (1)'s, tau = --lag-m / (mu v),
                        F = -m_c mu v psi'_lag - J_c (psi'_kin - psi'_lag) / tau + R sin(beta)
  true yaw, quasi-st.   the quasi-static force at the plant's true trailer yaw rate and heading
  true yaw + yaw accel. the same with the true trailer yaw acceleration, F - J_c psi''
  trailer yaw dynamics  the trailer with its yaw rate as a state on its axle's brush tyre with
                        relaxation, pinned behind the tractor's kinematic motion
                        (scripts/drawbar_force_models.py, TrailerYaw)
  two-body dynamics     both bodies as the dynamic plant has them (TwoBody)

The two dynamic predictions start once from the estimated hitch angle at rest in the tyres and
then run free, driven between samples by the measured steering angles (linear between two
samples), the commanded speed and the estimated slips, as a controller would have to drive them.
with m_c = m a / l, J_c = (I + m a^2) / l, l = RJ1 to the trailer axle, R = 0.06 x the trailer
axle's static load (the dynamic plant's defaults; hil/plant/plant_dynamics_config.hpp). For each,
the RMS error against the truth and the correlation with it, on curves and straights (the
trace's segment_tractor). Derivatives are central differences over the trace's samples.

Usage: scripts/drawbar-force-check.py TRACE.csv [--trailer-mass-kg 400] [--cg-ahead-m 0.10]
       [--yaw-inertia-kg-m2 160] [--from-s 5] [--lag-m 1.2]
"""
import argparse
import csv
import math
import sys

from drawbar_force_models import TrailerYaw, TwoBody, Vehicle, rk4

TRACTOR_WHEELBASE_M = 1.4  # components/model/vehicle_parameters.hpp
TRAILER_LENGTH_M = 1.3
DRAWBAR_LENGTH_M = 1.1
RJ1_TO_TRAILER_AXLE_M = 1.3  # hil/plant/rich_plant_config.hpp: drawbar_m + rj2_to_trailer_axle_m
ROLLING_RESISTANCE = 0.06
GRAVITY_MPS2 = 9.81


def unwrap(angles):
    out = [angles[0]]
    for a in angles[1:]:
        d = (a - out[-1] + math.pi) % (2.0 * math.pi) - math.pi
        out.append(out[-1] + d)
    return out


def derivative(x, t):
    n = len(x)
    return [(x[min(i + 1, n - 1)] - x[max(i - 1, 0)]) / (t[min(i + 1, n - 1)] - t[max(i - 1, 0)]) for i in range(n)]


def compare(prediction, truth, index):
    if not index:
        return float("nan"), float("nan")
    error = math.sqrt(sum((prediction[i] - truth[i]) ** 2 for i in index) / len(index))
    mp = sum(prediction[i] for i in index) / len(index)
    mt = sum(truth[i] for i in index) / len(index)
    cov = sum((prediction[i] - mp) * (truth[i] - mt) for i in index)
    sp = math.sqrt(sum((prediction[i] - mp) ** 2 for i in index))
    st = math.sqrt(sum((truth[i] - mt) ** 2 for i in index))
    return error, (cov / (sp * st) if sp > 0.0 and st > 0.0 else float("nan"))


def min_step(values):
    steps = [abs(b - a) for a, b in zip(values, values[1:]) if abs(b - a) > 1e-9]
    return min(steps) if steps else float("nan")


def dynamic_predictions(vehicle, t, v, delta_t, delta_i, beta, mu, kappa, eta, substeps):
    """TrailerYaw's and TwoBody's forces at each sample, running free from the first."""
    trailer, both = TrailerYaw(vehicle), TwoBody(vehicle)
    n = len(t)
    out_trailer, out_both = [0.0] * n, [0.0] * n
    speed = [mu[i] * v[i] for i in range(n)]
    yaw_rate = lambda i, steer: speed[i] * math.tan(kappa[i] * steer) / vehicle.wheelbase
    # Trailer: theta 0, phi from the estimated hitch angle (beta = theta - psi, psi = phi + delta_i).
    y_trailer = (0.0, -beta[0] - delta_i[0], yaw_rate(0, delta_t[0]), 0.0)
    y_both = (0.0, 0.0, 0.0, beta[0] + delta_i[0], speed[0], 0.0, yaw_rate(0, delta_t[0]),
              yaw_rate(0, delta_t[0]), 0.0, 0.0, 0.0)
    for k in range(n):
        if k:
            h = (t[k] - t[k - 1]) / substeps
            span = max(t[k] - t[k - 1], 1e-9)
            delta_i_rate = (delta_i[k] - delta_i[k - 1]) / span
            r_rate = (yaw_rate(k, delta_t[k]) - yaw_rate(k, delta_t[k - 1])) / span
            for s in range(substeps):
                f = (s + 0.5) / substeps
                steer_t = delta_t[k - 1] + f * (delta_t[k] - delta_t[k - 1])
                steer_i = delta_i[k - 1] + f * (delta_i[k] - delta_i[k - 1])
                inputs = (speed[k], yaw_rate(k, steer_t), r_rate, steer_i, delta_i_rate, eta[k])
                y_trailer = rk4(lambda z: trailer.evaluate(z, inputs)[0], y_trailer, h)
                y_both = both.step(y_both, (speed[k], steer_t, steer_i, delta_i_rate, kappa[k], eta[k]), h)
        out_trailer[k] = trailer.evaluate(y_trailer, (speed[k], yaw_rate(k, delta_t[k]), 0.0, delta_i[k], 0.0, eta[k]))[1]
        out_both[k] = both.evaluate(y_both, (speed[k], delta_t[k], delta_i[k], 0.0, kappa[k], eta[k]), 0.0)[1]
    return out_trailer, out_both


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("trace")
    parser.add_argument("--trailer-mass-kg", type=float, default=400.0)
    parser.add_argument("--cg-ahead-m", type=float, default=0.10)
    parser.add_argument("--yaw-inertia-kg-m2", type=float, default=160.0)
    parser.add_argument("--from-s", type=float, default=5.0)
    parser.add_argument("--lag-m", type=float, default=1.2)
    parser.add_argument("--substeps", type=int, default=10, help="integration steps per trace sample")
    args = parser.parse_args()
    with open(args.trace, newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["mode"] in ("COOPERATIVE", "DECENTRALIZED", "CENTRALIZED")]
    if len(rows) < 3 or "true_drawbar_lateral_n" not in rows[0]:
        print(f"{args.trace}: no controlled samples with true_drawbar_lateral_n", file=sys.stderr)
        return 2

    def col(name):
        return [float(r[name]) for r in rows]

    t = col("t_s")
    truth = col("true_drawbar_lateral_n")
    v, delta_t, delta_i = col("v_mps"), col("delta_t_rad"), col("delta_i_rad")
    # The hitch angle the controller predicts with: the estimated headings' difference
    # (components/control_stack/control_stack.cpp), theta - psi of the trailer's body.
    beta = [a - b for a, b in zip(unwrap(col("est_theta_rad")), unwrap(col("est_psi_rad")))]
    mu, kappa, eta = col("est_mu"), col("est_kappa"), col("est_eta")
    theta, psi = unwrap(col("true_theta_rad")), unwrap(col("true_psi_rad"))
    x_i, y_i = col("true_x_i_m"), col("true_y_i_m")

    m, a, inertia = args.trailer_mass_kg, args.cg_ahead_m, args.yaw_inertia_kg_m2
    pin_mass = m * a / RJ1_TO_TRAILER_AXLE_M
    pin_inertia = (inertia + m * a * a) / RJ1_TO_TRAILER_AXLE_M
    drag = ROLLING_RESISTANCE * m * GRAVITY_MPS2 * (1.0 - a / RJ1_TO_TRAILER_AXLE_M)

    def kinematic_yaw_rate(i):
        joint = eta[i] * delta_i[i] + beta[i]
        ratio = DRAWBAR_LENGTH_M / TRACTOR_WHEELBASE_M
        return mu[i] * v[i] / TRAILER_LENGTH_M * (math.sin(joint) - ratio * math.tan(kappa[i] * delta_t[i]) * math.cos(joint))

    n = len(t)
    kin_rate = [kinematic_yaw_rate(i) for i in range(n)]
    kin_accel = derivative(kin_rate, t)
    model_qs = [-pin_mass * mu[i] * v[i] * kin_rate[i] + drag * math.sin(beta[i]) for i in range(n)]
    model_dyn = [model_qs[i] - pin_inertia * kin_accel[i] for i in range(n)]
    model_lag = []
    lagged = kin_rate[0]
    for i in range(n):
        step = t[i] - t[i - 1] if i else 0.0
        tau = max(args.lag_m / max(mu[i] * v[i], 0.3), 1e-3)
        lagged += (1.0 - math.exp(-step / tau)) * (kin_rate[i] - lagged)
        model_lag.append(-pin_mass * mu[i] * v[i] * lagged - pin_inertia * (kin_rate[i] - lagged) / tau +
                         drag * math.sin(beta[i]))
    speed = [math.hypot(p, q) for p, q in zip(derivative(x_i, t), derivative(y_i, t))]
    rate = derivative(psi, t)
    accel = derivative(rate, t)
    true_qs = [-pin_mass * speed[i] * rate[i] - drag * math.sin(psi[i] - theta[i]) for i in range(n)]
    true_dyn = [true_qs[i] - pin_inertia * accel[i] for i in range(n)]

    vehicle = Vehicle(m, a, inertia)
    trailer_yaw, two_body = dynamic_predictions(vehicle, t, v, delta_t, delta_i, beta, mu, kappa, eta, args.substeps)

    moving = [i for i in range(n) if t[i] > args.from_s and v[i] > 0.5]
    curves = [i for i in moving if rows[i]["segment_tractor"] != "straight"]
    straights = [i for i in moving if rows[i]["segment_tractor"] == "straight"]
    per_degree = vehicle.stiffness[2] * vehicle.trailer_load * math.pi / 180.0
    print(f"{args.trace}: the trailer axle's force per degree of slip {per_degree:.0f} N; the measured "
          f"steering angles' step {min_step(delta_i):.4f} rad")
    rms = lambda index: math.sqrt(sum(truth[i] ** 2 for i in index) / len(index)) if index else float("nan")
    print(f"{args.trace}: m_c {pin_mass:.0f} kg, J_c {pin_inertia:.0f} kg m, R {drag:.0f} N; "
          f"truth RMS curves {rms(curves):.0f} N ({len(curves)} samples), straights {rms(straights):.0f} N ({len(straights)})")
    print(f"  {'prediction':24s} {'curves: RMS error N':>20s} {'corr':>6s} {'straights: RMS error N':>23s} {'corr':>6s}")
    for name, prediction in (("none (0 N)", [0.0] * n), ("model, quasi-static", model_qs),
                             ("model + yaw accel.", model_dyn), ("model, lagged yaw", model_lag),
                             ("true yaw, quasi-st.", true_qs),
                             ("true yaw + yaw accel.", true_dyn),
                             ("trailer yaw dynamics", trailer_yaw), ("two-body dynamics", two_body)):
        ec, cc = compare(prediction, truth, curves)
        es, cs = compare(prediction, truth, straights)
        print(f"  {name:24s} {ec:20.1f} {cc:6.2f} {es:23.1f} {cs:6.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
