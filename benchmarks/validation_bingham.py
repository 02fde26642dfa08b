"""Validation of the Bingham scenes (issue: bi-viscosity Bingham and L-flow).

Runs the Bingham Poiseuille channel for beta = 0.5, 0.1, 0.01 (semi-implicit)
and beta = 0.5 with the paper's explicit step, the column collapse with a
stiff plug and with beta = 0.5, and the paper's L-flow test; writes
benchmarks/results/validation_bingham.json and the figures in docs/figures
that docs/validation.md shows.

    python benchmarks/validation_bingham.py          # ~25 min on 2 cores
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
FIG = os.path.join(ROOT, 'docs', 'figures')
RES = os.path.join(HERE, 'results')

KEYS = {
    'bingham_poiseuille': ('beta', 'viscous_step', 'H_over_dx', 't_final',
                           'steps', 'u_centre', 'u_centre_exact',
                           'profile_error_biviscosity', 'profile_error_bingham',
                           'yield_surface', 'yield_surface_exact',
                           'yield_surface_error_over_dx'),
    'bingham_collapse': ('beta', 'eta_p', 'tau_y', 'dx', 't_final', 'runout',
                         'runout_exact', 'runout_error', 'stopped',
                         'stop_time', 'front_speed_final', 'shape_rms',
                         'height_at_wall', 'height_at_wall_exact'),
    'l_flow': ('n_fluid', 'tau_y', 'eta_p', 'beta', 'viscous_step', 'steps',
               't_final', 'l_flow_final', 'stopped', 'stop_time',
               'end_wall_reached_time', 'front_speed_final',
               'arrival_order', 'first_lead_time', 'front_lead_fraction',
               'stagnation_area', 'stagnation_fraction_of_corner',
               'back_wall_mean_drop', 'mean_drop', 'escaped',
               'lubrication_l_flow'),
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
                              'l_flow_value.png']),
    ('l_flow_stiff', 'l_flow', ['--beta', '0.01', '--viscous-step',
                                'implicit'], ['l_flow_value.png',
                                              'l_flow_snapshots.png']),
]


def main(only=None):
    os.makedirs(FIG, exist_ok=True)
    os.makedirs(RES, exist_ok=True)
    path = os.path.join(RES, 'validation_bingham.json')
    out = json.load(open(path)) if os.path.exists(path) else {}
    tmp = tempfile.mkdtemp(prefix='isph_bingham_val_')
    for label, name, args, figs in CASES:
        if only and label not in only:
            continue
        d = os.path.join(tmp, label)
        cmd = [sys.executable, '-m', 'isph_bingham.cli', 'run', name] + args
        print('$', ' '.join(cmd[1:]), '-d', d, flush=True)
        vtk = [] if label == 'l_flow' else ['--no-vtk']
        subprocess.run(cmd + ['-d', d, '-q'] + vtk, check=True)
        if label == 'l_flow':   # the README's picture, made by our viewer
            subprocess.run([sys.executable, '-m', 'isph_bingham.cli', 'view',
                            d, '--scalar', 'layer'], check=True)
            shutil.copy(os.path.join(d, 'view_layer.png'),
                        os.path.join(FIG, 'l_flow_view_layer.png'))
        with open(os.path.join(d, 'results.json')) as f:
            r = json.load(f)
        out[label] = dict(command='isph-bingham run %s %s' % (name, ' '.join(args)),
                          **{k: r.get(k) for k in KEYS[name]})
        out[label]['run_time'] = r.get('monitor', {}).get('run_time')
        for fig in figs:
            root, ext = os.path.splitext(fig)
            dest = fig if label in ('l_flow',) else '%s_%s%s' % (root, label, ext)
            shutil.copy(os.path.join(d, fig), os.path.join(FIG, dest))
        with open(path, 'w') as f:
            json.dump(out, f, indent=2)
    print(json.dumps(out, indent=2))
    if os.environ.get('KEEP_RUNS') is None:
        shutil.rmtree(tmp)


if __name__ == '__main__':
    main(sys.argv[1:] or None)
