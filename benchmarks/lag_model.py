"""How much of the L-flow's dependence on dt can the lagged viscosity
alone carry? A one-dimensional model of the implicit viscous step, with
nothing else of the scheme: no projection, no free-surface test, no
particles.

    python benchmarks/lag_model.py

A Bingham layer of depth H on a slope s(t) (rho u_t = rho g s + d sigma /
dy, no slip at y = 0, sigma = 0 at the top), in cells of the L-flow's
default dx, with the bi-viscosity law of the scheme
(isph_bingham.rheology.effective_viscosity, the regularisation of the
L-flow's default critical strain rate, with the biviscosity law). Each step is the scheme's
(docs/theory.md, S8): backward Euler in u with eta_eff taken from the
velocities at the step's start. The layer starts in its steady flow at
1.6 times the yield slope s_y = tau_y / (rho g H) and the slope falls
linearly to 0.8 s_y over 2 s, so that the flow slows through the yield
stress and stops, as the L-flow's front does. Recorded: the top's travel
at 1, 2 and 3 s for the dt of benchmarks/small_dt.py, the spread over dt
and the order fitted to the three smallest dt; the steady start against
the exact profile's top speed (the model's own check). Two materials: the
L-flow's and a softer one (tau_y and eta_p a third of it).

Writes benchmarks/results/lag_model.json and docs/figures/lag_model.png.
"""
import os
import sys

import numpy as np
from scipy.linalg import solve_banded

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from common import (save_figure, scene, three_point_order,  # noqa: E402
                    write_result)

from isph_bingham.rheology import LAWS  # noqa: E402

DTS = (2.1e-3, 2e-3, 1.9e-3, 1e-3, 5e-4, 2.5e-4, 1e-4)
TIMES = (1.0, 2.0, 3.0)
DEPTH = 0.2          # m, the layer
SLOPES = (1.6, 0.8)  # start and end of the slope, in units of s_y
RAMP = 2.0           # s, the slope's fall
G = 9.81


class Layer:
    """The layer's nodes 1..N above the wall node 0 (u = 0); node N is the
    free top, half a cell."""

    def __init__(self, tau_y, eta_p, rho, beta, dy, law):
        self.tau_y, self.eta_p, self.rho, self.beta = tau_y, eta_p, rho, beta
        self.n = int(round(DEPTH / dy))
        self.dy = DEPTH / self.n
        self.law = law
        self.s_y = tau_y / (rho * G * DEPTH)

    def viscosity(self, u):
        """eta_eff on the N faces below each node, from u."""
        rate = np.abs(np.diff(np.concatenate([[0.0], u]))) / self.dy
        return np.array([self.law(r * r, self.tau_y, self.eta_p, self.beta,
                                  1000.0) for r in rate])

    def step(self, u, dt, s):
        """One backward-Euler step with eta_eff lagged from u."""
        n, dy, rho = self.n, self.dy, self.rho
        eta = self.viscosity(u)
        width = np.full(n, dy)
        width[-1] = dy / 2
        below = eta / (dy * width)              # face under node i
        above = np.zeros(n)
        above[:-1] = eta[1:] / (dy * width[:-1])  # face over node i
        ab = np.zeros((3, n))
        ab[1] = rho / dt + below + above
        ab[0, 1:] = -above[:-1]
        ab[2, :-1] = -below[1:]
        return solve_banded((1, 1), ab, rho * u / dt + rho * G * s)

    def slope(self, t):
        a, b = SLOPES
        return (a + (b - a) * min(t / RAMP, 1.0)) * self.s_y

    def steady(self):
        """The steady flow at the first slope (long steps to rest of the
        transient)."""
        u = np.zeros(self.n)
        for _ in range(2000):
            u = self.step(u, 0.05, SLOPES[0] * self.s_y)
        return u

    def travel(self, dt):
        """The top's travel [m] at TIMES, and its speed at the end."""
        u = self.steady()
        x, t, k, out = 0.0, 0.0, 0, {}
        nsteps = int(round(TIMES[-1] / dt))
        marks = {int(round(T / dt)): T for T in TIMES}
        for k in range(1, nsteps + 1):
            u = self.step(u, dt, self.slope(k * dt))
            x += dt * u[-1]
            if k in marks:
                out[str(marks[k])] = x
        return out, float(u[-1])


def main():
    lf = scene('l_flow').scheme
    law = LAWS[lf.rheology]
    gamma_c = lf.regularisation()['critical_shear_rate']
    materials = [('L-flow', lf.tau_y, lf.eta_p),
                 ('a third of it', lf.tau_y / 3, lf.eta_p / 3)]
    rows = []
    for label, tau, eta in materials:
        # the L-flow's critical strain rate, in this law's parameter
        beta = law.from_rate(tau, eta, gamma_c)['beta']
        layer = Layer(tau, eta, lf.rho0, beta, lf.dx, law.viscosity)
        runs = []
        for dt in DTS:
            at, speed = layer.travel(dt)
            runs.append(dict(dt=dt, travel_at=at, top_speed_end=speed))
        last = str(TIMES[-1])
        z = [r['travel_at'][last] for r in runs]
        # the steady start against the exact profile's top speed,
        # rho g s (H - h_p)^2 / (2 eta_p) with the plug h_p = tau_y /
        # (rho g s); and the diffusion number of a step at eta_p + tau_y /
        # (the start's mean strain rate)
        u0 = layer.steady()
        s1 = SLOPES[0] * layer.s_y
        plug = tau / (lf.rho0 * G * s1)
        exact_top = lf.rho0 * G * s1 * (DEPTH - plug) ** 2 / (2 * eta)
        rate = np.mean(np.abs(np.diff(np.concatenate([[0.0], u0]))) /
                       layer.dy)
        rows.append(dict(
            material=label, tau_y=tau, eta_p=eta, rho0=lf.rho0, beta=beta,
            critical_shear_rate=gamma_c,
            dy=layer.dy, cells=layer.n, depth=DEPTH, slopes=list(SLOPES),
            ramp=RAMP, s_y=layer.s_y, runs=runs,
            steady_top_speed=float(u0[-1]), exact_top_speed=exact_top,
            spread_2ms_to_smallest=z[DTS.index(2e-3)] / z[-1] - 1,
            # through the three smallest dt
            order=three_point_order(DTS[-3:], z[-3:]),
            mean_strain_rate=float(rate),
            diffusion_number_2ms=2e-3 * (eta + tau / rate) /
            (lf.rho0 * layer.dy ** 2)))
    write_result('lag_model', dict(rows=rows, times=list(TIMES),
                                   dts=list(DTS)),
                 command='python benchmarks/lag_model.py')
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 1, figsize=(6, 4))
    for row, m in zip(rows, 'os'):
        for T in TIMES:
            ax.semilogx([r['dt'] for r in row['runs']],
                        [1000 * r['travel_at'][str(T)] for r in row['runs']],
                        '-' + m, label='%s, t = %g s' % (row['material'], T))
    ax.set_xlabel('dt [s]')
    ax.set_ylabel('travel of the top [mm]')
    ax.set_title('1D Bingham layer, implicit step with eta_eff lagged',
                 fontsize=10)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, 'lag_model.png')


if __name__ == '__main__':
    main()
