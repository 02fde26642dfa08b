"""The run record: what a run did, step by step, and its results.json.

:class:`RunRecord` owns the per-step monitor (t at the end of the step,
dt, max |u| of the moving arrays, volume error), writes ``results.json``
(the scene's observables, the resolved scheme parameters, the monitor
summary and the summary of every part it is handed) and keeps the
histories of the run across a restart.

Histories survive a restart: each is a named list of rows (the monitor's,
the front tracker's, a scene's tracers). At every dump the rows added
since the last dump are appended to ``<fname>_history.jsonl`` in the
output directory, one JSON line tagged with the dump's step count. A run
restarted from a dump of step c reads the history file beside that dump,
keeps the lines up to step c and carries on, so the histories, and every
observable computed from them, cover the whole run. A line cut short by a
kill is ignored.
"""
import json
import os

import numpy as np


def jsonable(obj):
    """``obj`` with NumPy scalars and arrays turned into Python ones."""
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, np.floating):
        return float(obj)
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj


def write_json(path, data):
    """Write ``data`` as sorted, indented JSON (atomic rename)."""
    tmp = path + '.tmp'
    with open(tmp, 'w') as f:
        json.dump(jsonable(data), f, indent=2, sort_keys=True)
        f.write('\n')
    os.replace(tmp, path)
    return path


def density_sum(pa, n):
    """``(sum n*/n0, count)`` over the particles of array ``pa`` (``n``
    real particles) not at the free surface, where n* is the number
    density at the predicted positions (the quantity the PPE drives to
    n0) and n0 the reference of each particle."""
    if not n or 'surf' not in pa.properties:
        return 0.0, 0
    inner = pa.surf[:n] < 0.5
    return float(np.sum(pa.n[:n][inner] / pa.n_ref[:n][inner])), \
        int(inner.sum())


def read_history(path, count):
    """{name: rows} from the history file ``path``, lines up to step
    ``count``; ``None`` when there is no such file."""
    if not os.path.isfile(path):
        return None
    rows = {}
    with open(path) as f:
        for line in f:
            try:
                entry = json.loads(line)
            except ValueError:     # a line cut short by a kill
                continue
            if entry['count'] > count:
                continue
            for name, new in entry['rows'].items():
                rows.setdefault(name, []).extend(tuple(r) for r in new)
    return rows


class RunRecord:
    """Per-step monitor, histories kept across restarts, results.json."""

    def __init__(self, output_dir, fname, moving, ranks=None):
        self.output_dir = output_dir
        # on several ranks (parallel.Ranks): the monitor is reduced over
        # them and rank 0 alone writes
        self.ranks = ranks
        self.root = ranks is None or ranks.rank == 0
        self.fname = fname
        self.moving = list(moving)
        self.monitor = []           # (t, dt, u_max, volume error) per step
        self.histories = {'monitor': self.monitor}
        self.flushed = {'monitor': 0}
        self.restart = None
        self.parameters = {}

    @property
    def history_path(self):
        return os.path.join(self.output_dir, self.fname + '_history.jsonl')

    def keep_history(self, name, rows):
        """Keep the list ``rows`` (owned by a part) across restarts."""
        self.histories[name] = rows
        self.flushed[name] = 0

    def step(self, particles, t, dt):
        """One monitor row for the step that ended at ``t``."""
        umax, dens = 0.0, (0.0, 0)
        for pa in particles:
            if pa.name not in self.moving:
                continue
            n = pa.get_number_of_particles(real=True)
            if n:
                u2 = pa.u[:n] ** 2 + pa.v[:n] ** 2 + pa.w[:n] ** 2
                umax = max(umax, float(np.sqrt(u2.max())))
            if pa.name == self.moving[0]:
                dens = density_sum(pa, n)
        if self.ranks is not None:
            umax = self.ranks.max(umax)
            dens = self.ranks.sum(np.array(dens))
        total, count = dens
        vol = float(count / total - 1.0) if count else 0.0
        self.monitor.append((t, dt, umax, vol))

    def flush(self, count):
        """Append the rows added since the last dump (called at a dump)."""
        new = {}
        for name, rows in self.histories.items():
            new[name] = rows[self.flushed[name]:]
            self.flushed[name] = len(rows)
        if not self.root:
            return
        with open(self.history_path, 'a') as f:
            f.write(json.dumps(jsonable(dict(count=count, rows=new))) + '\n')

    def start(self, restart_file=None, count=0, t=0.0):
        """Begin the history file: empty for a new run; for a run restarted
        from ``restart_file`` (a dump of step ``count`` at time ``t``) the
        histories up to that step, read from the history file beside it."""
        old = None
        if restart_file is not None:
            src = os.path.join(os.path.dirname(os.path.abspath(restart_file)),
                               self.fname + '_history.jsonl')
            old = read_history(src, count)
            self.restart = dict(file=os.path.abspath(restart_file), t=t,
                                count=count, history=old is not None)
        if self.ranks is not None:
            # every rank has read the old history before rank 0 starts
            # the new one, which may be the same file (a restart in place)
            self.ranks.comm.Barrier()
        if self.root and os.path.exists(self.history_path):
            os.remove(self.history_path)
        if old:
            for name, rows in self.histories.items():
                rows[:] = old.get(name, [])
            self.flush(count)

    def monitor_series(self, volume=False):
        """(t, dt, umax[, volume error]) arrays of the steps recorded."""
        k = 4 if volume else 3
        if not self.monitor:
            return tuple(np.zeros(0) for _ in range(k))
        return tuple(np.array(c) for c in list(zip(*self.monitor))[:k])

    def summary(self, run_time=None):
        """Every step of the run in a few numbers."""
        t, dt, umax, vol = self.monitor_series(volume=True)
        if not len(t):
            return {}
        k = int(np.argmax(np.abs(vol)))
        # max-pooled over at most 200 blocks of steps, so no spike is lost
        blocks = np.array_split(np.arange(len(t)), min(200, len(t)))
        pooled = [(float(t[b[-1]]), float(umax[b].max()),
                   float(np.abs(vol[b]).max())) for b in blocks]
        j = int(np.argmax(umax))
        return dict(steps=len(t), t_end=float(t[-1]), run_time=run_time,
                    dt_min=float(dt.min()),
                    dt_max=float(dt.max()), u_max=float(umax.max()),
                    u_max_time=float(t[j]),
                    pooled_time=[p[0] for p in pooled],
                    pooled_u_max=[p[1] for p in pooled],
                    pooled_volume_error=[p[2] for p in pooled],
                    volume_error_max=float(abs(vol[k])),
                    volume_error_max_time=float(t[k]),
                    volume_error_final=float(vol[-1]))

    def write_results(self, results, parts):
        """results.json: the scene's ``results``, then, unless the scene
        set them, ``parameters`` (the resolved scheme parameters),
        ``restart`` and one entry per part of ``parts`` ({key: summary})."""
        results = dict(results)
        results.setdefault('parameters', self.parameters)
        results.setdefault('restart', self.restart)
        for key, value in parts.items():
            results.setdefault(key, value)
        if not self.root:
            return results
        return write_json(os.path.join(self.output_dir, 'results.json'),
                          results)
