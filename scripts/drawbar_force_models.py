"""Two dynamic predictions of the drawbar's lateral force for scripts/drawbar-force-check.py.

TrailerYaw: the trailer alone with its yaw rate as a state, pinned at RJ1 and steered at RJ2, on
its axle's brush tyre whose lateral deflection relaxes over the relaxation length (the dynamic
plant's trailer, hil/plant/drawbar_dynamics.cpp), driven by the tractor's kinematic motion: the
rear axle at mu v along its heading without side slip, theta' = mu v tan(kappa delta_t) / L_t.
TwoBody: both bodies as the dynamic plant has them (its equations on level ground: masses, yaw
inertias, three brush tyres with relaxation, the drive's speed constraint), driven by the speed and
steering angles alone. Both integrate with RK4 at a fixed step; the pin force on the tractor is
the tyre's force on the trailer less the trailer's mass times its acceleration, across the tractor.
"""
import math

GRAVITY_MPS2 = 9.81
ROLLING_FADE_MPS = 0.05  # hil/plant/drawbar_dynamics.cpp


def _e(angle):
    return (math.cos(angle), math.sin(angle))


def _n(angle):
    return (-math.sin(angle), math.cos(angle))


def _dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def _axpy(y, a, x):
    return tuple(p + a * q for p, q in zip(y, x))


def brush_n(tan_alpha, stiffness_n_per_rad, friction, load_n):
    limit = friction * load_n
    r = stiffness_n_per_rad * abs(tan_alpha) / (3.0 * limit)
    return math.copysign(limit if r >= 1.0 else limit * (1.0 - (1.0 - r) ** 3), tan_alpha)


def rk4(deriv, y, h):
    k1 = deriv(y)
    k2 = deriv(_axpy(y, 0.5 * h, k1))
    k3 = deriv(_axpy(y, 0.5 * h, k2))
    k4 = deriv(_axpy(y, h, k3))
    return tuple(p + h / 6.0 * (a + 2.0 * b + 2.0 * c + d) for p, a, b, c, d in zip(y, k1, k2, k3, k4))


class Vehicle:
    """The dynamic plant's defaults (hil/plant/plant_dynamics_config.hpp, rich_plant_config.hpp)."""

    def __init__(self, trailer_mass_kg=400.0, cg_ahead_m=0.10, yaw_inertia_kg_m2=160.0):
        self.m_i, self.a_i, self.I_i = trailer_mass_kg, cg_ahead_m, yaw_inertia_kg_m2
        self.m_t, self.I_t, self.cg_t = 900.0, 420.0, 0.56
        self.wheelbase, self.rj1, self.drawbar, self.rj2_axle = 1.4, 1.1, 0.2, 1.1
        self.stiffness = (5.0, 6.0, 5.0)  # per newton of load: front, rear, trailer
        self.relaxation_m, self.damping_s, self.friction, self.rolling = 0.4, 0.05, 0.8, 0.06
        on_drawbar = self.m_i * GRAVITY_MPS2 * self.a_i / self.rj2_axle
        self.trailer_load = self.m_i * GRAVITY_MPS2 - on_drawbar
        self.front_load = (self.m_t * GRAVITY_MPS2 * self.cg_t - on_drawbar * self.rj1) / self.wheelbase
        self.rear_load = self.m_t * GRAVITY_MPS2 + on_drawbar - self.front_load

    def tyre(self, k, deflection, velocity, heading):
        """Lateral force, deflection rate and forward speed of tyre k (0 front, 1 rear, 2 trailer)."""
        load = (self.front_load, self.rear_load, self.trailer_load)[k]
        stiffness = self.stiffness[k] * load
        forward, lateral = _dot(_e(heading), velocity), _dot(_n(heading), velocity)
        rate = lateral - abs(forward) * deflection / self.relaxation_m
        force = (-brush_n(deflection / self.relaxation_m, stiffness, self.friction, load) -
                 self.damping_s * stiffness / self.relaxation_m * rate)
        return force, rate, forward


class TrailerYaw:
    """State (theta, phi, phi', deflection): phi the drawbar's heading, psi = phi + delta_i.
    Inputs (u, r, r', delta_i, delta_i', eta): the rear axle's speed, the tractor's yaw rate and
    its rate, the trailer's steering and its rate, the trailer's side slip."""

    def __init__(self, vehicle):
        self.v = vehicle

    def evaluate(self, y, inputs):
        v = self.v
        theta, phi, w, deflection = y
        u, r, r_dot, delta, delta_dot, eta = inputs
        et, nt = _e(theta), _n(theta)
        psi, w_psi = phi + delta, w + delta_dot
        pin_v = tuple(u * a - v.rj1 * r * b for a, b in zip(et, nt))
        pin_a = tuple(u * r * b - v.rj1 * r_dot * b + v.rj1 * r * r * a for a, b in zip(et, nt))
        nf, npsi, ef, epsi = _n(phi), _n(psi), _e(phi), _e(psi)
        behind = v.rj2_axle - v.a_i  # RJ2 to the centre of gravity
        axle_v = tuple(p - v.drawbar * w * a - v.rj2_axle * w_psi * b for p, a, b in zip(pin_v, nf, npsi))
        heading = phi + eta * delta
        lateral, rate, forward = v.tyre(2, deflection, axle_v, heading)
        drag = v.rolling * v.trailer_load * math.tanh(forward / ROLLING_FADE_MPS)
        force = tuple(lateral * a - drag * b for a, b in zip(_n(heading), _e(heading)))
        j_cg = tuple(-v.drawbar * a - behind * b for a, b in zip(nf, npsi))
        j_axle = tuple(-v.drawbar * a - v.rj2_axle * b for a, b in zip(nf, npsi))
        bias = tuple(p + v.drawbar * w * w * a + behind * w_psi * w_psi * b for p, a, b in zip(pin_a, ef, epsi))
        w_dot = (_dot(j_axle, force) - v.m_i * _dot(j_cg, bias)) / (v.m_i * _dot(j_cg, j_cg) + v.I_i)
        on_tractor = tuple(f - v.m_i * (b + j * w_dot) for f, b, j in zip(force, bias, j_cg))
        return (r, w, w_dot, rate), _dot(nt, on_tractor)


def _solve(a, b):
    n = len(b)
    m = [list(row) + [b[i]] for i, row in enumerate(a)]
    for i in range(n):
        p = max(range(i, n), key=lambda k: abs(m[k][i]))
        m[i], m[p] = m[p], m[i]
        for k in range(i + 1, n):
            f = m[k][i] / m[i][i]
            for j in range(i, n + 1):
                m[k][j] -= f * m[i][j]
    x = [0.0] * n
    for i in range(n - 1, -1, -1):
        x[i] = (m[i][n] - sum(m[i][j] * x[j] for j in range(i + 1, n))) / m[i][i]
    return x


class TwoBody:
    """State (x_t, y_t, theta, beta, their rates, three deflections), beta = theta - phi as in the
    plant. Inputs (u, delta_t, delta_i, delta_i', kappa, eta); the drive holds u."""

    def __init__(self, vehicle):
        self.v = vehicle

    def _point(self, q, qd, chain, delta, delta_dot):
        """A chain point: jacobian rows (2 x 4), time velocity and bias, as ChainPoint::add."""
        jac = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]]
        tv, bias = [0.0, 0.0], [0.0, 0.0]
        for length, c, d in chain:
            angle = _dot(c, q) + d * delta
            rate = _dot(c, qd) + d * delta_dot
            along, across = _e(angle), _n(angle)
            for i in range(2):
                for j in range(4):
                    jac[i][j] += length * across[i] * c[j]
                tv[i] += length * d * delta_dot * across[i]
                bias[i] -= length * rate * rate * along[i]
        vel = tuple(_dot(jac[i], qd) + tv[i] for i in range(2))
        return jac, vel, bias

    def evaluate(self, y, inputs, acceleration):
        v = self.v
        q, qd = y[0:4], y[4:8]
        u, delta_t, delta_i, delta_i_dot, kappa, eta = inputs
        yaw, phi = (0.0, 0.0, 1.0, 0.0), (0.0, 0.0, 1.0, -1.0)
        rj1 = [(-v.rj1, yaw, 0.0)]
        axle = rj1 + [(-v.drawbar, phi, 0.0), (-v.rj2_axle, phi, 1.0)]
        trailer_cg = rj1 + [(-v.drawbar, phi, 0.0), (-(v.rj2_axle - v.a_i), phi, 1.0)]
        points = [self._point(q, qd, c, delta_i, delta_i_dot)
                  for c in ([(v.wheelbase, yaw, 0.0)], [], axle, [(v.cg_t, yaw, 0.0)], trailer_cg)]
        theta, psi = q[2], _dot(phi, q) + delta_i
        headings = (theta + kappa * delta_t, theta, psi - (1.0 - eta) * delta_i)
        generalised = [0.0] * 4
        rates = [0.0] * 3
        trailer_tyre = (0.0, 0.0)
        for k in range(3):
            jac, vel, _ = points[k]
            lateral, rates[k], forward = v.tyre(k, y[8 + k], vel, headings[k])
            force = tuple(lateral * a for a in _n(headings[k]))
            if k == 2:
                drag = v.rolling * v.trailer_load * math.tanh(forward / ROLLING_FADE_MPS)
                force = tuple(f - drag * a for f, a in zip(force, _e(headings[k])))
                trailer_tyre = force
            for j in range(4):
                generalised[j] += jac[0][j] * force[0] + jac[1][j] * force[1]
        (jt, _, bt), (ji, _, bi) = points[3][0:3], points[4][0:3]
        mass = [[v.m_t * (jt[0][a] * jt[0][b] + jt[1][a] * jt[1][b]) + v.m_i * (ji[0][a] * ji[0][b] + ji[1][a] * ji[1][b]) +
                 v.I_t * yaw[a] * yaw[b] + v.I_i * phi[a] * phi[b] for b in range(4)] for a in range(4)]
        rhs = [generalised[a] - v.m_t * (jt[0][a] * bt[0] + jt[1][a] * bt[1]) - v.m_i * (ji[0][a] * bi[0] + ji[1][a] * bi[1])
               for a in range(4)]
        drive = (math.cos(theta), math.sin(theta), 0.0, 0.0)
        sideways = -math.sin(theta) * qd[0] + math.cos(theta) * qd[1]
        kkt = [mass[a] + [-drive[a]] for a in range(4)] + [list(drive) + [0.0]]
        solution = _solve(kkt, rhs + [acceleration - qd[2] * sideways])
        qdd = solution[0:4]
        trailer_acceleration = tuple(_dot(ji[i], qdd) + bi[i] for i in range(2))
        on_tractor = tuple(f - v.m_i * a for f, a in zip(trailer_tyre, trailer_acceleration))
        return tuple(qd) + tuple(qdd) + tuple(rates), _dot(_n(theta), on_tractor)

    def step(self, y, inputs, h):
        theta = y[2]
        acceleration = (inputs[0] - (math.cos(theta) * y[4] + math.sin(theta) * y[5])) / h
        y = rk4(lambda z: self.evaluate(z, inputs, acceleration)[0], y, h)
        off = inputs[0] - (math.cos(y[2]) * y[4] + math.sin(y[2]) * y[5])
        return y[0:4] + (y[4] + off * math.cos(y[2]), y[5] + off * math.sin(y[2])) + y[6:]
