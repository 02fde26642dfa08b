"""``isph-bingham``: run the examples (mirroring ``pysph run``) and look at
their results.

    isph-bingham list
    isph-bingham run NAME [PySPH and example options]
    isph-bingham vtk OUTPUT_DIR           convert PySPH output files to VTK
    isph-bingham view OUTPUT_DIR [--scalar p] [--view xy|iso|top] [--surface]
                      [--no-solids] [--gif] [--interactive]
    isph-bingham fit l_flow --l-flow-value 0.56 [--time-to-500 2.1]
                      [--rho0 2300] [--tolerance 0.005] [--exact]
                      [--output fit.json]

``run NAME`` is the same as ``python -m isph_bingham.examples.NAME``.
``view`` writes OUTPUT_DIR/view_<scalar>.png (and view_<scalar>.gif with
--gif) off-screen; --interactive opens a window where a display exists.
``fit`` estimates tau_y (and eta_p, given a time) from a measured test
(isph_bingham.fit; ``fit l_flow -h`` lists its options).
"""
import argparse
import sys

from . import examples
from .examples import example_names


class OneLineParser(argparse.ArgumentParser):
    """argparse with its errors as one line (and exit status 2), like
    every other error of the command line."""

    def error(self, message):
        print('error: %s (%s -h lists the options)' % (message, self.prog),
              file=sys.stderr)
        sys.exit(2)


def _summary(module):
    doc = (module.__doc__ or '').strip().splitlines()
    return doc[0] if doc else ''


def main(argv=None):
    try:
        return _main(argv)
    except BrokenPipeError:
        # the reader of stdout went away (`isph-bingham list | head`):
        # nothing left to say, and no traceback about it
        import os
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1


def _main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    usage = ('usage: isph-bingham list | run NAME [options] | vtk DIR | '
             'view DIR | fit SCENE [options] (run NAME -h lists the '
             'options)')
    if not argv or argv[0] in ('-h', '--help'):
        print(__doc__.strip())
        return 0
    cmd, rest = argv[0], argv[1:]
    if cmd == 'list':
        for name in example_names():
            print('%-20s %s' % (name, _summary(examples.module(name))))
        return 0
    if cmd == 'run':
        if not rest:
            print('error: run needs an example name; one of: %s'
                  % ', '.join(example_names()), file=sys.stderr)
            return 2
        name = rest[0]
        if examples.resolve(name, warn=False) not in example_names():
            print('error: no example %r; one of: %s'
                  % (name, ', '.join(example_names())), file=sys.stderr)
            return 2
        name = examples.resolve(name)
        sys.argv = ['isph-bingham run ' + name] + rest[1:]
        # PySPH's Application (half a second to import) only where a run
        # needs it
        from .app import main as run_app
        run_app(examples.app_class(name), rest[1:], fname=name)
        return 0
    if cmd in ('vtk', 'view'):
        return _view(cmd, rest)
    if cmd == 'fit':
        from .fit import main as fit_main
        return fit_main(rest)
    print('error: unknown command %r; %s' % (cmd, usage), file=sys.stderr)
    return 2


def _find_pvd(outdir):
    import glob
    import os
    pvds = sorted(glob.glob(os.path.join(outdir, 'vtk', '*.pvd')))
    if pvds:
        return pvds[0]
    from .output import convert
    return convert(outdir)


def viewer_views():
    from .viewer import VIEWS
    return VIEWS


def _view(cmd, rest):
    import os
    ap = OneLineParser(prog='isph-bingham ' + cmd)
    ap.add_argument('output_dir')
    if cmd == 'view':
        ap.add_argument('--scalar', default='p',
                        help='point array to colour by (p, velocity, '
                        'eta_eff, Pi, yielded, layer, n, ...)')
        ap.add_argument('--time', type=float, default=None,
                        help='dump nearest to this time (default: last)')
        ap.add_argument('--gif', action='store_true',
                        help='also write an animation of every dump')
        ap.add_argument('--view', default='xy', choices=viewer_views(),
                        help='camera: xy (2D runs, the default), iso or '
                        'top (3D runs, y up)')
        ap.add_argument('--surface', action='store_true',
                        help='3D runs: draw the fluid as its reconstructed '
                        'free surface instead of particles')
        ap.add_argument('--no-solids', action='store_false', dest='solids',
                        help='leave the wall particles out')
        ap.add_argument('--interactive', action='store_true',
                        help='open a window (needs a display)')
    a = ap.parse_args(rest)
    if not os.path.isdir(a.output_dir):
        print('error: %s is not a directory' % a.output_dir, file=sys.stderr)
        return 2
    try:
        if cmd == 'vtk':
            from .output import convert
            print(convert(a.output_dir))
            return 0
        from . import viewer
        pvd = _find_pvd(a.output_dir)
        if a.interactive:
            if not viewer.has_display():
                print('error: --interactive needs a display (DISPLAY is not '
                      'set)', file=sys.stderr)
                return 2
            viewer.interactive(pvd, a.scalar)
            return 0
        png = os.path.join(a.output_dir, 'view_%s.png' % a.scalar)
        print(viewer.snapshot(pvd, png, a.scalar, a.time, view=a.view,
                              solids=a.solids, surface=a.surface))
        if a.gif:
            print(viewer.animate(pvd, png[:-4] + '.gif', a.scalar))
    except (FileNotFoundError, ValueError) as e:
        print('error: %s' % e, file=sys.stderr)
        return 2
    return 0


if __name__ == '__main__':
    sys.exit(main())
