"""Bingham column collapse in a channel with side walls, in 3D.

What:      the column collapse of isph_bingham.examples.bingham_collapse
           (--column-width x --column-height, released at t = 0 against a
           symmetry plane at x = 0) in a channel --width wide along z with
           no-slip side walls and floor; run until it stops.
Reference: the arrested state with the yield stress on the floor and both
           side walls, x_N - x = (rho g W / (2 tau_y)) [h - (W/2) ln(1 +
           2h/W)], filled with the column's volume (exact.channel_runout,
           docs/theory.md S12): the clean check of the side-wall formula
           that the L-box's hopper does not give. As W grows it tends to the
           2D lubrication runout of the collapse (also reported).
Settings:  the collapse's: tau_y 50 Pa, eta_p 2 Pa s, its beta, dx = 10 mm,
           dt <= 1 ms, --width 0.1 m.
Run:       isph-bingham run channel_collapse [--width 0.1 --tau-y 50]
Results:   results.json (runout, runout_exact (side walls), runout_error,
           runout_2d, runout_final and band, stopped, ...) and
           channel_collapse.png (final shape, seen from the side, against
           the side-wall profile; front in time).
"""
from isph_bingham.app import main, require_min
from isph_bingham.exact import (channel_profile, channel_runout,
                                lubrication_runout)
from isph_bingham.examples.bingham_collapse import BinghamCollapse
from isph_bingham.geometry import check_fits


class ChannelCollapse(BinghamCollapse):
    dim = 3
    reference_name = 'side walls'
    picture = 'channel_collapse.png'
    scene_name = 'channel_collapse'

    def add_scene_options(self, group):
        super().add_scene_options(group)
        group.add_argument('--width', type=float, default=0.1,
                           help='channel width along z [m]')

    def consume_scene_options(self):
        require_min('--width', self.options.width, 0.0, 'm')
        super().consume_scene_options()
        self.depth = self.options.width

    def create_particles(self):
        check_fits('--width', self.depth, self.dx, minimum=3)
        return super().create_particles()

    def arrested_runout(self):
        s = self.scheme
        return channel_runout(self.a * self.b * self.depth, self.depth,
                              s.tau_y, s.rho0, self.g)[0]

    def arrested_profile(self, x, x_front):
        s = self.scheme
        return channel_profile(x, x_front, self.depth, s.tau_y, s.rho0,
                               self.g)

    def reference_results(self):
        """The width and the 2D (no side walls) runout beside S12's."""
        s = self.scheme
        return dict(width=self.depth, runout_2d=float(lubrication_runout(
            self.a * self.b, s.tau_y, s.rho0, self.g)))

if __name__ == '__main__':
    main(ChannelCollapse)
