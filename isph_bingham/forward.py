"""Forward runs of a scene at given material parameters, kept in a cache.

A rheology fit (:mod:`isph_bingham.fit`) asks the model "what does this
scene give at tau_y, eta_p, rho0?". Each answer is a full run of the scene
at its default settings in a fresh Python (``isph-bingham run NAME``), and
its results.json is kept in a local SQLite cache keyed by the scene, the
parameters and the model's code (its version and a hash of the source a
run's numbers come from), so asking again costs nothing and a changed
model never reads an old run.

The cache lives at ``$ISPH_BINGHAM_CACHE`` or, without it, in the user's
cache folder (``$XDG_CACHE_HOME``, else ``~/.cache``) as
``isph_bingham/forward_runs.sqlite``. A file there that is not this cache
(not SQLite, another program's tables, another schema) or an entry that
does not read back as a run's results is ignored with a one-line warning:
it is never trusted, and never overwritten.
"""
import hashlib
import json
import os
import sqlite3
import sys
import tempfile
import time

from . import __version__
from .errors import InputError

APPLICATION = 'isph_bingham forward runs'
SCHEMA = '1'
#: what a run needs besides the material: no VTK, no dumps but the first
#: and last (the fit reads results.json only)
RUN_ARGS = ('--no-vtk', '--pfreq', '100000')


def warn(msg):
    print('warning: %s' % msg, file=sys.stderr)


def default_path():
    """Where the cache lives (see the module's docstring)."""
    if os.environ.get('ISPH_BINGHAM_CACHE'):
        return os.environ['ISPH_BINGHAM_CACHE']
    base = os.environ.get('XDG_CACHE_HOME') or os.path.join(
        os.path.expanduser('~'), '.cache')
    return os.path.join(base, 'isph_bingham', 'forward_runs.sqlite')


#: modules that do not change a run's numbers: a change to them keeps the
#: cache
NOT_MODEL = ('fit.py', 'forward.py', 'cli.py', 'viewer.py')
_fingerprint = []


def model_fingerprint():
    """A hash of the package's version and of the source of everything a
    run's numbers come from (the package's .py and .pyx files but
    NOT_MODEL), so that a changed model never reads an old run."""
    if not _fingerprint:
        here = os.path.dirname(os.path.abspath(__file__))
        h = hashlib.sha256(__version__.encode())
        for sub in ('', 'examples'):
            d = os.path.join(here, sub)
            for name in sorted(os.listdir(d)):
                if name.endswith(('.py', '.pyx')) and name not in NOT_MODEL:
                    h.update(name.encode())
                    with open(os.path.join(d, name), 'rb') as f:
                        h.update(f.read())
        _fingerprint.append(h.hexdigest())
    return _fingerprint[0]


def run_key(scene, params):
    """The cache key of a run: the scene, its parameters (to 10 digits) and
    the model's fingerprint."""
    canon = [scene, sorted((k, '%.10g' % float(v)) for k, v in params.items()),
             model_fingerprint()]
    return hashlib.sha256(json.dumps(canon).encode()).hexdigest()


def run_args(params):
    """The command-line options of a run at ``params`` ({'tau_y': ...})."""
    args = []
    for k in sorted(params):
        args += ['--' + k.replace('_', '-'), '%.10g' % float(params[k])]
    return args + list(RUN_ARGS)


class Cache:
    """The SQLite cache of forward runs; ``path=None``: no cache (every
    lookup misses, nothing is stored)."""

    def __init__(self, path):
        self.path = path
        self.db = None
        if path is None:
            return
        fresh = not os.path.exists(path)
        try:
            if fresh:
                os.makedirs(os.path.dirname(os.path.abspath(path)),
                            exist_ok=True)
            db = sqlite3.connect(path, timeout=30)
            if fresh:
                self._create(db)
            else:
                self._check(db)
            self.db = db
        except (sqlite3.Error, OSError, ValueError) as e:
            warn('ignoring the forward-run cache %s (%s); runs are not '
                 'cached' % (path, str(e).splitlines()[0]))

    @staticmethod
    def _create(db):
        with db:
            db.execute('CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT)')
            db.execute('CREATE TABLE runs (key TEXT PRIMARY KEY, scene TEXT,'
                       ' args TEXT, results TEXT, created TEXT)')
            db.executemany('INSERT INTO meta VALUES (?, ?)',
                           [('application', APPLICATION),
                            ('schema', SCHEMA)])

    @staticmethod
    def _check(db):
        try:
            meta = dict(db.execute('SELECT key, value FROM meta'))
        except sqlite3.Error:
            raise ValueError('not a forward-run cache')
        if meta.get('application') != APPLICATION:
            raise ValueError('not a forward-run cache')
        if meta.get('schema') != SCHEMA:
            raise ValueError('schema %s, not %s' % (meta.get('schema'),
                                                    SCHEMA))

    def get(self, scene, params):
        """The cached results of ``scene`` at ``params``, or None."""
        if self.db is None:
            return None
        try:
            row = self.db.execute('SELECT results FROM runs WHERE key = ?',
                                  (run_key(scene, params),)).fetchone()
        except sqlite3.Error as e:
            warn('forward-run cache %s unreadable (%s); running again'
                 % (self.path, e))
            return None
        if row is None:
            return None
        try:
            res = json.loads(row[0])
            if not isinstance(res, dict) or res.get('scene') != scene:
                raise ValueError('not a %s result' % scene)
        except ValueError as e:
            warn('ignoring a corrupted entry of the forward-run cache %s '
                 '(%s)' % (self.path, str(e).splitlines()[0]))
            return None
        return res

    def put(self, scene, params, results):
        if self.db is None:
            return
        try:
            with self.db:
                self.db.execute(
                    'INSERT OR REPLACE INTO runs VALUES (?, ?, ?, ?, ?)',
                    (run_key(scene, params), scene,
                     ' '.join(run_args(params)), json.dumps(results),
                     time.strftime('%Y-%m-%d %H:%M:%S UTC', time.gmtime())))
        except sqlite3.Error as e:
            warn('could not store a run in the forward-run cache %s (%s)'
                 % (self.path, e))


def run(scene, params, cache=None, env=None):
    """The results.json of ``scene`` at ``params`` (from ``cache`` when it
    holds them); a failed run raises InputError with its one-line
    error."""
    from .examples import read_results, run_in_subprocess
    hit = cache.get(scene, params) if cache is not None else None
    if hit is not None:
        return hit
    with tempfile.TemporaryDirectory(prefix='isph_fit_') as out:
        t0 = time.time()
        p = run_in_subprocess(scene, run_args(params), out, env=env)
        res = read_results(out)
        if p.returncode != 0 or res is None:
            last = (p.stderr.strip().splitlines() or ['no results'])[-1]
            raise InputError('the forward run isph-bingham run %s %s failed:'
                             ' %s' % (scene, ' '.join(run_args(params)),
                                      last))
    res['run_time'] = time.time() - t0
    res['command'] = ' '.join(['isph-bingham', 'run', scene] +
                              run_args(params))
    if cache is not None:
        cache.put(scene, params, res)
    return res


def run_many(scene, points, cache=None, jobs=2, env=None):
    """:func:`run` at each parameter set of ``points``, ``jobs`` at a
    time; the results in the order given."""
    from concurrent.futures import ThreadPoolExecutor, as_completed
    # SQLite connections stay on the thread that made them: look up and
    # store here (each run as it ends, so that an interrupted set of runs
    # resumes), run in the pool
    out = [cache.get(scene, p) if cache is not None else None
           for p in points]
    with ThreadPoolExecutor(max(1, jobs)) as pool:
        todo = {pool.submit(run, scene, points[k], None, env): k
                for k, r in enumerate(out) if r is None}
        for fut in as_completed(todo):
            k = todo[fut]
            out[k] = fut.result()
            if cache is not None:
                cache.put(scene, points[k], out[k])
    return out
