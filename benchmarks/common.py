"""What every benchmark shares: running a scene, its values, provenance.

- :func:`run_scene` runs ``isph-bingham run NAME`` in a subprocess and
  returns its results.json (the one "run an example, read its results"
  helper of the benchmarks and the tests);
- :func:`scene` gives a scene's app with its options parsed and its scheme
  configured (nothing compiled), so benchmarks read a scene's defaults,
  h, time-step limits and velocity scale from the scene and the scheme
  instead of typing them again;
- :func:`run_many` runs one scene over several argument lists, a few at
  a time;
- :func:`write_result` writes a benchmark's JSON with the commit, the
  command and the machine that made it (:func:`provenance`);
  :func:`save_figure` writes its chart into docs/figures;
- :func:`commit_tree` gives another commit's code, built, beside this
  checkout, for the benchmarks that time a change against its base in
  one run, and :func:`code_of` the way to run a tree's code.
"""
import contextlib
import json
import os
import platform
import shlex
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
RESULTS = os.path.join(HERE, 'results')
FIGURES = os.path.join(ROOT, 'docs', 'figures')
sys.path.insert(0, ROOT)


def scene(name, argv=()):
    """The scene's configured app (isph_bingham.examples.configured)."""
    from isph_bingham.examples import configured
    return configured(name, argv)


def scene_command(name, args=()):
    """The command line of a run, as a user types it."""
    return ' '.join(['isph-bingham', 'run', name] + [str(a) for a in args])


def run_scene(name, args, out, env=None, check=True, cwd=None):
    """Run scene ``name`` with ``args`` into ``out``; return (results or
    None, the CompletedProcess). ``check``: raise on a failed run; ``env``
    and ``cwd`` as :func:`code_of` gives them, to run another tree."""
    from isph_bingham.examples import read_results, run_in_subprocess
    print('$', scene_command(name, args), flush=True)
    p = run_in_subprocess(name, args, out, env=env, cwd=cwd)
    if check and p.returncode != 0:
        raise RuntimeError('%s failed (%d): %s' % (
            scene_command(name, args), p.returncode, p.stderr.strip()))
    return read_results(out), p


def run_many(name, arg_lists, tmp, jobs=2, check=True):
    """Run scene ``name`` once per argument list in ``arg_lists``,
    ``jobs`` at a time, each into its own directory under ``tmp``;
    [(results or None, CompletedProcess)] in the order given."""
    from concurrent.futures import ThreadPoolExecutor

    def one(k):
        return run_scene(name, arg_lists[k], os.path.join(tmp, 'c%d' % k),
                         check=check)
    with ThreadPoolExecutor(jobs) as pool:
        return list(pool.map(one, range(len(arg_lists))))


def save_figure(fig, name, dpi=100):
    """docs/figures/NAME of the matplotlib figure ``fig``, then close it."""
    import matplotlib.pyplot as plt
    os.makedirs(FIGURES, exist_ok=True)
    fig.savefig(os.path.join(FIGURES, name), dpi=dpi)
    plt.close(fig)


def git(*args):
    try:
        return subprocess.run(['git'] + list(args), cwd=ROOT, text=True,
                              capture_output=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return None


def code_of(tree, **env):
    """``dict(env=..., cwd=...)`` for a subprocess that is to run the
    package of the checkout ``tree`` (``env``: more variables). Both are
    needed: ``python -m`` puts its working directory before PYTHONPATH on
    the module path, so a benchmark started in one checkout would
    otherwise run that checkout's code whatever PYTHONPATH says."""
    return dict(env=dict(os.environ, PYTHONPATH=tree, **env), cwd=tree)


@contextlib.contextmanager
def commit_tree(rev, tmp):
    """``(folder, full commit)``: commit ``rev`` checked out in a
    temporary git worktree under ``tmp``, its compiled modules built there
    (run its code as :func:`code_of` says); the worktree is removed
    afterwards. A ``rev`` that names no commit exits with a one-line
    error."""
    full = git('rev-parse', '--verify', '--quiet', str(rev) + '^{commit}')
    if not full:
        sys.exit('error: %s is not a commit of this repository' % rev)
    tree = os.path.join(tmp, 'base')
    subprocess.run(['git', 'worktree', 'add', '-f', '--detach', tree, full],
                   cwd=ROOT, check=True, capture_output=True)
    try:
        subprocess.run([sys.executable, 'setup.py', '-q', 'build_ext',
                        '--inplace'], cwd=tree, check=True,
                       capture_output=True)
        yield tree, full
    finally:
        subprocess.run(['git', 'worktree', 'remove', '--force', tree],
                       cwd=ROOT, capture_output=True)


def provenance(command=None):
    """Which code, command and machine made a result."""
    # the code: results and figures a run writes do not count
    dirty = git('status', '--porcelain', '--untracked-files=no', '--',
                'isph_bingham', 'benchmarks', 'setup.py',
                ':!benchmarks/results')
    cpu = platform.processor() or platform.machine()
    try:
        with open('/proc/cpuinfo') as f:
            names = [ln.split(':', 1)[1].strip() for ln in f
                     if ln.startswith('model name')]
        cpu = names[0] if names else cpu
    except OSError:
        pass
    import pysph
    return dict(
        commit=git('rev-parse', 'HEAD'), code_modified=bool(dirty),
        command=command or ' '.join(
            ['python', 'benchmarks/' + os.path.basename(sys.argv[0])] +
            sys.argv[1:]),
        date=time.strftime('%Y-%m-%d %H:%M:%S UTC', time.gmtime()),
        machine=dict(cpu=cpu, cores=os.cpu_count(),
                     system=platform.platform(),
                     python=platform.python_version(),
                     pysph=getattr(pysph, '__version__', None)))


def add_variant_options(ap, what):
    """``--with="OPTIONS"`` (added to every run of ``what``) and ``--label
    NAME`` (the result then goes to BASE_NAME.json) on the parser ``ap``;
    check them together with :func:`variant`."""
    ap.add_argument('--with', dest='extra', default='',
                    help='options added to every %s run' % what)
    ap.add_argument('--label', default=None,
                    help='with --with: the result is BASE_LABEL.json')


def variant(ap, a, base, refused=''):
    """The result name (``base``, or ``base_LABEL`` with ``--with``) and
    the quoted command line of the script, so that a ``--with=OPTIONS``
    with spaces reads back as one word; a one-line error unless --with and
    --label come together, and if ``refused`` (what --with needs and the
    arguments lack) is given with --with."""
    if bool(a.extra) != bool(a.label) or (a.extra and refused):
        ap.error('--with and --label go together' +
                 (', ' + refused if refused else ''))
    command = ' '.join(['python benchmarks/' + os.path.basename(sys.argv[0])]
                       + [shlex.quote(x) for x in sys.argv[1:]])
    return (base + '_' + a.label if a.label else base), command


def write_result(name, data, command=None):
    """benchmarks/results/NAME.json with the provenance of ``data``."""
    os.makedirs(RESULTS, exist_ok=True)
    out = dict(data)
    out['provenance'] = provenance(command)
    path = os.path.join(RESULTS, name + '.json')
    with open(path + '.tmp', 'w') as f:
        json.dump(out, f, indent=2, sort_keys=True)
        f.write('\n')
    os.replace(path + '.tmp', path)
    print('wrote', os.path.relpath(path, ROOT))
    return path


def series_at(t, z, times):
    """{str(T): z(T)}, linear in t, for each T in ``times``; None for a T
    outside the series."""
    import numpy as np
    t, z = np.asarray(t, float), np.asarray(z, float)
    return {str(T): (float(np.interp(T, t, z))
                     if t[0] <= T <= t[-1] + 1e-6 else None) for T in times}


def l_flow_at(r, times):
    """The L-flow value [m] at ``times`` of an L-flow results.json ``r``
    (its series is every 50th step: it is ended with the last value)."""
    return series_at(list(r['time']) + [r['t_final']],
                     list(r['l_flow']) + [r['l_flow_last']], times)


def failure(p):
    """The last line a failed run wrote to stderr (its one-line error)."""
    return (p.stderr.strip().splitlines() or [''])[-1]


def dumps(out, scene_name):
    """The output files of the run of ``scene_name`` in ``out``, in step
    order."""
    import glob
    return sorted(glob.glob(os.path.join(out, scene_name + '_*.npz')),
                  key=lambda f: int(f.rsplit('_', 1)[1][:-4]))


def read_result(name):
    """benchmarks/results/NAME.json, or None."""
    path = os.path.join(RESULTS, name + '.json')
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def correlation(a, b):
    """sum(a b) / sqrt(sum(a^2) sum(b^2)) over every entry (0 for a zero
    field)."""
    import numpy as np
    den = np.sqrt(np.sum(a * a) * np.sum(b * b))
    return float(np.sum(a * b) / den) if den > 0 else 0.0


def three_point_order(h, v):
    """The order p of v(h) = v_0 + C h^p through three values at h[0] >
    h[1] > h[2] (bisection on p in [0.1, 8]; None if none fits)."""
    target = (v[0] - v[1]) / (v[1] - v[2])

    def f(p):
        return (h[0] ** p - h[1] ** p) / (h[1] ** p - h[2] ** p) - target
    lo, hi = 0.1, 8.0
    if f(lo) * f(hi) > 0:
        return None
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(lo) * f(mid) > 0 else (lo, mid)
    return 0.5 * (lo + hi)


def rest_row(r, times):
    """The fields of a run to rest (or to its --tf) that the L-flow
    benchmarks report, from its results.json ``r``: the final value and its
    band, whether the stop rule fired, the time to 500 mm, the value at
    ``times``, the steps, the time loop and the particles lost."""
    m = r['monitor']
    return dict(l_flow_final=r['l_flow_final'], band=r['l_flow_final_band'],
                stopped=r['stopped'], t_final=r['t_final'],
                time_to_500=r['time_to_500'], l_flow_at=l_flow_at(r, times),
                steps=m['steps'], run_time=m['run_time'],
                escaped=r['escaped'])


def rest_rows(cases, times, prefix, jobs=2, more=None):
    """Run ``isph-bingham run l_flow ARGS`` for each ``(fields, args)`` of
    ``cases`` (``jobs`` at a time, in a fresh folder named ``prefix``...)
    and return one row each: ``fields``, the command and its return code,
    then :func:`rest_row` (and ``more(r)``, a dict, where given) of a run
    that succeeded or the one-line error of one that failed."""
    import tempfile
    tmp = tempfile.mkdtemp(prefix=prefix)
    rows = []
    for (fields, args), (r, p) in zip(cases, run_many(
            'l_flow', [a for _, a in cases], tmp, jobs, check=False)):
        row = dict(fields, command=scene_command('l_flow', args),
                   returncode=p.returncode)
        if p.returncode == 0:
            row.update(rest_row(r, times), **(more(r) if more else {}))
        else:
            row.update(error=failure(p))
        rows.append(row)
        print(fields, {k: row.get(k) for k in ('l_flow_final', 'stopped',
                                               'steps', 'error')},
              flush=True)
    return rows


def run_here(args):
    """Run ``isph-bingham run ARGS`` in this process (so that hooks set on
    its classes take part) into a fresh folder; its results.json."""
    import json
    import tempfile
    from isph_bingham.cli import main as cli
    tmp = tempfile.mkdtemp(prefix='isph_here_')
    try:
        cli(['run'] + list(args) + ['-q', '-d', tmp])
    except SystemExit as e:
        if e.code:
            raise
    with open(os.path.join(tmp, 'results.json')) as f:
        return json.load(f)
