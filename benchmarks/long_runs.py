"""Long runs: the hydrostatic tank for 50 000 steps and the L-flow to 10 s.

    isph-bingham run water_at_rest --tf 100 --pfreq 1000 --no-vtk
    isph-bingham run l_flow --tf 10 --no-until-stop

(dt = 2 ms and 0.1 ms: 50 000 and 100 000 steps.) From every dump: max |u|,
the volume error n0 / mean(n*) - 1 over the particles not at the free
surface, and for the tank the interior pressure RMS error against
rho g (H - y); from results.json the per-step maxima. Writes
benchmarks/results/long_runs.json and docs/figures/long_runs.png.

    python benchmarks/long_runs.py [--reuse DIR]

--reuse DIR takes the two runs from DIR/tank_long and DIR/lflow10 (made by
exactly the commands above with -d) instead of running them again (about
10 and 25 minutes on this machine).
"""
import argparse
import json
import os
import tempfile

import numpy as np

from common import FIGURES as FIG, run_scene, scene, scene_command, \
    write_result

from isph_bingham.examples import read_results
RUNS = {'tank_long': ['water_at_rest', '--tf', '100', '--pfreq', '1000',
                      '--no-vtk'],
        'lflow10': ['l_flow', '--tf', '10', '--no-until-stop']}


def series(out):
    from pysph.solver.utils import get_files, load
    t, umax, vol, arrays = [], [], [], []
    for fn in get_files(out):
        d = load(fn)
        f = d['arrays']['fluid']
        t.append(float(d['solver_data']['t']))
        umax.append(float(np.sqrt(f.u ** 2 + f.v ** 2).max()))
        inner = f.surf < 0.5
        n0 = float(f.n0[0])             # the lattice number density
        vol.append(float(1.0 / np.mean(f.n[inner] / n0) - 1.0)
                   if inner.any() and t[-1] > 0 else 0.0)
        arrays.append(f)
    return np.array(t), np.array(umax), np.array(vol), arrays


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--reuse', default=None)
    a = ap.parse_args()
    base = a.reuse or tempfile.mkdtemp(prefix='isph_long_')
    res = {}
    for key, args in RUNS.items():
        out = os.path.join(base, key)
        if a.reuse:
            r = read_results(out)
        else:
            r, _ = run_scene(args[0], args[1:], out)
        t, umax, vol, arrays = series(out)
        entry = dict(command=scene_command(args[0], args[1:]),
                     steps=r['monitor']['steps'], t_end=r['monitor']['t_end'],
                     u_max_every_step=r['monitor']['u_max'],
                     volume_error_max_every_step=r['monitor']['volume_error_max'],
                     dump_time=t, u_max_dumps=umax, volume_error_dumps=vol,
                     ppe=r.get('ppe'))
        if key == 'tank_long':
            H, g = r['H'], scene(args[0], args[1:]).g
            entry.update(p_rms_error_dumps=[0.0] + list(r['p_rms_error_series']),
                         p_rms_error_final=r['p_rms_error'],
                         p_rms_error_max=r['p_rms_error_max_over_dumps'],
                         u_scale=float(np.sqrt(g * H)), escaped=r['escaped'],
                         u_rms_dumps=[float(np.sqrt(np.mean(f.u ** 2 + f.v ** 2)))
                                      for f in arrays])
        else:
            entry.update(escaped=r['escaped'], l_flow_final=r['l_flow_final'],
                         stopped=r['stopped'], stop_time=r['stop_time'],
                         front_speed_final=r['front_speed_final'],
                         l_flow_time=r['time'], l_flow=r['l_flow'])
        res[key] = entry
    res = json.loads(json.dumps(res, default=lambda x: np.asarray(x).tolist()))
    write_result('long_runs', res)
    plot(res, os.path.join(FIG, 'long_runs.png'))
    print(json.dumps({k: {kk: vv for kk, vv in v.items()
                          if not isinstance(vv, (list, np.ndarray))}
                      for k, v in res.items()}, indent=2, default=str))


def plot(res, path):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 3, figsize=(15, 4))
    tk = res['tank_long']
    ax[0].semilogy(tk['dump_time'], np.maximum(tk['u_max_dumps'], 1e-9) /
                   tk['u_scale'], 'b-', label='max |u|')
    ax[0].semilogy(tk['dump_time'], np.maximum(tk['u_rms_dumps'], 1e-9) /
                   tk['u_scale'], 'c-', label='rms |u|')
    ax[0].semilogy(tk['dump_time'], np.maximum(tk['p_rms_error_dumps'], 1e-9),
                   'r-', label='p RMS error / (rho g H)')
    ax[0].semilogy(tk['dump_time'], np.maximum(np.abs(tk['volume_error_dumps']),
                                               1e-9), 'k-',
                   label='|volume error|')
    ax[0].set_title('hydrostatic tank, %d steps' % tk['steps'], fontsize=9)
    ax[0].set_xlabel('t [s]')
    ax[0].set_ylabel('fraction (velocities / sqrt(gH))')
    ax[0].legend(fontsize=7)
    lf = res['lflow10']
    ax[1].plot(lf['l_flow_time'], np.array(lf['l_flow']) * 1000, 'k-')
    ax[1].set_xlabel('t [s]')
    ax[1].set_ylabel('L-flow value [mm]')
    ax[1].set_title('L-flow, paper settings, %d steps' % lf['steps'],
                    fontsize=9)
    ax[2].semilogy(lf['dump_time'], np.maximum(lf['u_max_dumps'], 1e-9), 'b-',
                   label='max |u| [m/s]')
    ax[2].semilogy(lf['dump_time'], np.maximum(np.abs(lf['volume_error_dumps']),
                                               1e-9), 'k-',
                   label='|volume error|')
    ax[2].set_xlabel('t [s]')
    ax[2].legend(fontsize=7)
    ax[2].set_title('L-flow: speed and volume error at the dumps', fontsize=9)
    for a in ax:
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


if __name__ == '__main__':
    main()
