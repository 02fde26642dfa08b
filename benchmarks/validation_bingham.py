"""Validation of the Bingham scenes (issue: bi-viscosity Bingham and L-flow).

Runs the Bingham Poiseuille channel for beta = 0.5, 0.1, 0.01 (semi-implicit)
and beta = 0.5 with the paper's explicit step, the column collapse with a
stiff plug and with beta = 0.5, and the paper's L-flow test (each case
records its own provenance: ``python benchmarks/validation_bingham.py
LABEL ...`` reruns those cases only); writes
benchmarks/results/validation_bingham.json and the figures in docs/figures
that docs/validation.md shows.

    python benchmarks/validation_bingham.py [LABEL ...]
"""
import os
import shutil
import subprocess
import sys
import tempfile

from common import FIGURES as FIG, provenance, read_result, run_scene, \
    scene_command, write_result

KEYS = {
    'bingham_poiseuille': ('H_over_dx', 't_final',
                           'steps', 'u_centre', 'u_centre_exact',
                           'profile_error_biviscosity', 'profile_error_bingham',
                           'yield_surface', 'yield_surface_exact',
                           'yield_surface_error_over_dx'),
    'bingham_collapse': ('t_final', 'runout',
                         'runout_exact', 'runout_error', 'stopped',
                         'stop_time', 'front_speed_final', 'shape_rms',
                         'height_at_wall', 'height_at_wall_exact'),
    'l_flow': ('n_fluid', 'steps',
               't_final', 'l_flow_final', 'stopped', 'stop_time',
               'end_wall_reached_time', 'front_speed_final',
               'arrival_order', 'first_lead_time', 'front_lead_fraction',
               'stagnation_area', 'stagnation_fraction_of_corner',
               'back_wall_mean_drop', 'mean_drop', 'escaped',
               'lubrication_l_flow', 'l_flow_last', 'l_flow_final_band',
               'time_to_500', 'l_flow_speed', 'arrest_law',
               'centre_line_mean_drop'),
}

CASES = [
    ('poiseuille_beta0.5', 'bingham_poiseuille', [], ['bingham_poiseuille.png']),
    ('poiseuille_beta0.1', 'bingham_poiseuille', ['--beta', '0.1', '--tf', '10'], []),
    ('poiseuille_beta0.01', 'bingham_poiseuille', ['--beta', '0.01', '--tf', '10'],
     ['bingham_poiseuille.png']),
    ('poiseuille_beta0.5_explicit', 'bingham_poiseuille',
     ['--viscous-step', 'explicit', '--timestep', '1.7e-4', '--pfreq', '10000'], []),
    ('collapse_stiff', 'bingham_collapse', [], ['bingham_collapse.png']),
    ('collapse_beta0.5', 'bingham_collapse', ['--beta', '0.5'],
     ['bingham_collapse.png']),
    ('l_flow', 'l_flow', [], ['l_flow_snapshots.png', 'l_flow_pathlines.png',
                              'l_flow_value.png', 'l_flow_displacement.png']),
    ('l_flow_paper', 'l_flow', ['--paper'], []),
    # the control: the same viscosity without a yield stress, to tell the
    # yield stress's stagnation from the no-slip walls' drag
    ('l_flow_newtonian', 'l_flow', ['--tau-y', '0'],
     ['l_flow_displacement.png']),
]


def main(only=None):
    os.makedirs(FIG, exist_ok=True)
    labels = [c[0] for c in CASES]
    # cases of another run are kept, each with its own provenance
    out = {k: v for k, v in (read_result('validation_bingham') or {}).items()
           if k in labels}
    tmp = tempfile.mkdtemp(prefix='isph_bingham_val_')
    for label, name, args, figs in CASES:
        if only and label not in only:
            continue
        d = os.path.join(tmp, label)
        vtk = [] if label == 'l_flow' else ['--no-vtk']
        r, _ = run_scene(name, args + vtk, d)
        if label == 'l_flow':   # the README's picture, made by our viewer
            subprocess.run([sys.executable, '-m', 'isph_bingham.cli', 'view',
                            d, '--scalar', 'layer'], check=True)
            shutil.copy(os.path.join(d, 'view_layer.png'),
                        os.path.join(FIG, 'l_flow_view_layer.png'))
        p = r['parameters']
        out[label] = dict(command=scene_command(name, args),
                          parameters={k: p[k] for k in (
                              'dx', 'tau_y', 'eta_p', 'beta', 'rho0',
                              'viscous_step', 'rheology', 'eta_max')},
                          **{k: r.get(k) for k in KEYS[name]})
        out[label]['run_time'] = r['monitor'].get('run_time')
        out[label]['dt_min'] = r['monitor'].get('dt_min')
        out[label]['dt_max'] = r['monitor'].get('dt_max')
        out[label]['provenance'] = provenance(
            'python benchmarks/validation_bingham.py ' + label)
        for fig in figs:
            root, ext = os.path.splitext(fig)
            dest = fig if label in ('l_flow',) else '%s_%s%s' % (root, label, ext)
            shutil.copy(os.path.join(d, fig), os.path.join(FIG, dest))
        write_result('validation_bingham', out,
                     command='python benchmarks/validation_bingham.py')
    if os.environ.get('KEEP_RUNS') is None:
        shutil.rmtree(tmp)


if __name__ == '__main__':
    main(sys.argv[1:] or None)
