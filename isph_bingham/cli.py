"""``isph-bingham``: list and run the examples, mirroring ``pysph run``.

    isph-bingham list
    isph-bingham run NAME [PySPH and example options]

``run NAME`` is the same as ``python -m isph_bingham.examples.NAME``.
"""
import importlib
import pkgutil
import sys

import isph_bingham.examples as examples_pkg

from .app import ISPHApp, main as run_app


def example_names():
    return sorted(m.name for m in pkgutil.iter_modules(examples_pkg.__path__)
                  if not m.name.startswith('_'))


def _app_class(module):
    for obj in vars(module).values():
        if isinstance(obj, type) and issubclass(obj, ISPHApp) and \
                obj is not ISPHApp and obj.__module__ == module.__name__:
            return obj
    raise SystemExit('error: %s defines no example application'
                     % module.__name__)


def _summary(module):
    doc = (module.__doc__ or '').strip().splitlines()
    return doc[0] if doc else ''


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    usage = ('usage: isph-bingham list | run NAME [options] '
             '(run NAME -h lists the options)')
    if not argv or argv[0] in ('-h', '--help'):
        print(__doc__.strip())
        return 0
    cmd, rest = argv[0], argv[1:]
    if cmd == 'list':
        for name in example_names():
            mod = importlib.import_module('isph_bingham.examples.' + name)
            print('%-20s %s' % (name, _summary(mod)))
        return 0
    if cmd == 'run':
        if not rest:
            print('error: run needs an example name; one of: %s'
                  % ', '.join(example_names()), file=sys.stderr)
            return 2
        name = rest[0]
        if name not in example_names():
            print('error: no example %r; one of: %s'
                  % (name, ', '.join(example_names())), file=sys.stderr)
            return 2
        mod = importlib.import_module('isph_bingham.examples.' + name)
        sys.argv = ['isph-bingham run ' + name] + rest[1:]
        run_app(_app_class(mod), rest[1:], fname=name)
        return 0
    print('error: unknown command %r; %s' % (cmd, usage), file=sys.stderr)
    return 2


if __name__ == '__main__':
    sys.exit(main())
