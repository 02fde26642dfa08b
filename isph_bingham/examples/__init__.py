"""The scenes, each a PySPH Application in a module of this package.

This is the one place that finds a scene by name: the command line
(``isph-bingham run NAME``), the top-level ``examples/`` scripts, the
benchmarks and the tests all go through :func:`app_class` and
:func:`configured`.

Two scenes were renamed because PySPH ships examples of the same names
(``pysph run dam_break`` runs PySPH's own): the old names still run, with
a warning naming the new one.
"""
import importlib
import pkgutil
import sys

#: old name -> new name
RENAMED = {'dam_break': 'water_dam_break',
           'hydrostatic_tank': 'water_at_rest'}


def example_names():
    """The scenes' module names, sorted."""
    return sorted(m.name for m in pkgutil.iter_modules(__path__)
                  if not m.name.startswith('_'))


def resolve(name, warn=True):
    """The scene's current name; an old name warns on stderr."""
    new = RENAMED.get(name)
    if new is not None:
        if warn:
            print('warning: the example %r is now %r (PySPH has its own %r)'
                  % (name, new, name), file=sys.stderr)
        return new
    return name


def module(name):
    return importlib.import_module(__name__ + '.' + resolve(name))


def app_class(name):
    """The Application class defined in the scene's module."""
    from isph_bingham.app import ISPHApp
    mod = module(name)
    for obj in vars(mod).values():
        if isinstance(obj, type) and issubclass(obj, ISPHApp) and \
                obj is not ISPHApp and obj.__module__ == mod.__name__:
            return obj
    raise LookupError('%s defines no example application' % mod.__name__)


def configured(name, argv=()):
    """The scene's app with ``argv`` parsed and consumed and its scheme
    configured, as a run would have them, but no particles made and
    nothing compiled: what benchmarks read the scene's values from."""
    app = app_class(name)(fname=resolve(name, warn=False))
    app.options = app.arg_parse.parse_args(list(map(str, argv)))
    app.scheme.consume_user_options(app.options)
    app.consume_user_options()
    app.configure_scheme()
    return app


def run_script(path, argv=None):
    """Run the scene named by the script ``path`` (examples/NAME.py at the
    top of the repository), as ``python -m isph_bingham.examples.NAME``."""
    import os
    from isph_bingham.app import main
    name = resolve(os.path.splitext(os.path.basename(path))[0])
    return main(app_class(name), argv, fname=name)


def run_in_subprocess(name, args, out, env=None, quiet=True, timeout=None,
                      cwd=None):
    """Run ``isph-bingham run NAME ARGS -d OUT`` in a fresh Python (what
    the tests and benchmarks do, so that each run compiles and fails on
    its own), in the folder ``cwd`` (None: this one); return the
    CompletedProcess, output captured."""
    import subprocess
    cmd = [sys.executable, '-m', 'isph_bingham.cli', 'run', name,
           '-d', str(out)] + (['-q'] if quiet else []) + [str(a) for a in args]
    return subprocess.run(cmd, capture_output=True, text=True, env=env,
                          timeout=timeout, cwd=cwd)


def read_results(out):
    """The results.json a run wrote into ``out``, or None."""
    import json
    import os
    path = os.path.join(str(out), 'results.json')
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)
