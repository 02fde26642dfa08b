"""Rebuild every benchmark and validation result, then the docs (automan).

PySPH's projects reproduce their figures with automan; so does this one.
Each benchmark script is a problem whose one command writes its JSON
(benchmarks/results/, with the commit, command and machine) and its
figure (docs/figures/); automan keeps each command's log and status in
outputs/NAME/ and does not run a finished command again. When the
commands are done, the report step regenerates docs/performance.md and
docs/validation.md from the JSON (running it twice changes nothing).

    pip install automan                 # once (or: pip install -e '.[automate]')
    python automate.py                  # everything not yet done, then the docs
    python automate.py ValidationCore   # one problem (names: -h)
    python automate.py -f               # run the commands again (force)
    python benchmarks/report.py         # only regenerate the docs

Jobs run one at a time: the timings are serial and the machine is shared.
The full set takes a few hours on a 2-core machine (the L-flow and the
long runs are the longest).
"""
import os
import sys

from automan.api import Automator, Problem
from automan.automation import CommandTask

ROOT = os.path.dirname(os.path.abspath(__file__))
_CHAIN = {}


def chain(sim_dir):
    """One CommandTask per benchmark, each depending on the one before,
    so they run one at a time (automan schedules by the free cores it
    measures, which a shared machine never has; and no two timings may
    overlap). Built once per simulation directory."""
    if sim_dir not in _CHAIN:
        tasks, prev = {}, None
        for cls in BENCHMARKS:
            cmd = ' '.join([sys.executable, os.path.join(
                ROOT, 'benchmarks', cls.script)] + list(cls.args))
            prev = CommandTask(cmd, os.path.join(sim_dir, cls.__name__,
                                                 'run'),
                               dict(n_core=1, n_thread=1),
                               depends=[prev] if prev else None)
            tasks[cls.__name__] = prev
        _CHAIN[sim_dir] = tasks
    return _CHAIN[sim_dir]


class Benchmark(Problem):
    """One script of benchmarks/, run once with its arguments."""
    script = None
    args = ()

    def get_requires(self):
        return [(self.get_name(), chain(self.sim_dir)[self.get_name()])]

    def run(self):
        self.make_output_dir()


def benchmark(name, script, *args):
    return type(name, (Benchmark,), dict(script=script, args=args))


BENCHMARKS = [
    benchmark('ValidationCore', 'validation_core.py'),
    benchmark('ValidationBingham', 'validation_bingham.py'),
    benchmark('OperatorConvergence', 'operator_convergence.py'),
    benchmark('LongRuns', 'long_runs.py'),
    benchmark('StabilityMap', 'stability_map.py'),
    benchmark('BinghamCost', 'bingham_cost.py'),
    benchmark('SpeedAccuracy', 'speed_accuracy.py'),
    benchmark('PPEScaling', 'ppe_scaling.py'),
    benchmark('ProfileStep', 'profile_step.py'),
    benchmark('ProfileStepDx006', 'profile_step.py', '--label', 'dx0.06',
              'water_dam_break', '--dx', '0.06', '--tf', '0.64'),
    benchmark('ProfileStepN1e4', 'profile_step.py', '--label', 'n1e4',
              'water_dam_break', '--dx', '0.014', '--tf', '0.3'),
    benchmark('LFlowTiming', 'lflow_timing.py'),
    benchmark('VTKOverhead', 'vtk_overhead.py'),
    benchmark('FitSurrogate', 'fit_surrogate.py'),
    benchmark('FitRoundtrip', 'fit_roundtrip.py'),
]


class Report(Problem):
    """docs/performance.md and docs/validation.md from the JSON, after
    every benchmark's command has finished."""

    def get_commands(self):
        return []

    def get_requires(self):
        return list(chain(self.sim_dir).items())

    def run(self):
        sys.path.insert(0, os.path.join(ROOT, 'benchmarks'))
        import report
        report.main()


if __name__ == '__main__':
    automator = Automator(simulation_dir=os.path.join(ROOT, 'outputs'),
                          output_dir=os.path.join(ROOT, 'outputs', 'report'),
                          all_problems=BENCHMARKS + [Report])
    automator.run()
