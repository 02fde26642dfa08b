"""The L-flow in OpenFOAM's interFoam: an independent mesh-based reference.

    bash run.sh setup-openfoam        # once: Debian's openfoam package
    python benchmarks/openfoam_lflow.py [--case DX NU0_FACTOR MAX_DT ...]
                                       [--tf 10] [--jobs 2]

By default four runs: dx = 5 and 2.5 mm at nu0 = 1000 eta_p / rho and
maxDeltaT = 2 ms, then at dx = 5 mm nu0 ten times larger (the
regularisation) and maxDeltaT four times smaller (the time step).
`--tau-y 0` runs the cases with no yield stress (the Newtonian control,
nu = eta_p / rho) into openfoam_lflow_tau0.json.

The case is written here from the L-flow scene's own defaults (box,
fill and material: `isph-bingham run l_flow`), with no SPH code in the
loop: a 2D volume-of-fluid run (interFoam, laminar, Herschel-Bulkley with
n = 1, i.e. nu = min(nu0, tau_y / (rho gammaDot) + eta_p / rho), air above
with rho 1 and nu 1.48e-5, no surface tension). Mesh: three blocks of
square cells of side dx (the hopper's foot, the hopper above the channel,
the channel), lined up with the hopper wall and the channel's ceiling.
Walls: no-slip, `fixedFluxPressure`, zero-gradient alpha (90 degree
contact angle); the ceiling is a wall over the first half of the
channel, as in the SPH box. The top of the hopper and the second half of
the ceiling are open (`totalPressure` 0): interFoam's air is
incompressible, and in a closed channel it could not leave, the concrete
filling the whole gate at t = 0. An open ceiling near the gate would let
the material under the hopper's head out through it; the open half is
where the material stays below the ceiling, and the run records the
concrete's area to show it is kept. The regularisation cap nu0 is --nu0-factor times
eta_p / rho (the shared collapse reference's choice; its README there
shows what nu0 moves). Time: Euler, adaptive with maxCo = maxAlphaCo =
0.5 up to --max-dt; PIMPLE with the momentum predictor (without it a
viscous slump is far too slow), one outer and three pressure correctors.

The L-flow value is measured from the gate, on the columns of cells: the
front is where the concrete in a column, sum(alpha) dy, first falls below
half a cell (dx / 2) walking from the gate, placed linearly between that
column's centre and the one before. (The floor row alone will not do:
behind the front it keeps a mixed alpha of 0.5-0.7, air held in the
no-slip cell, and at dx = 2.5 mm it falls below 0.5 in places far behind
the front.) Writes
benchmarks/results/openfoam_lflow.json: for each run its dx, nu0, the
series (every --write s), the concrete's area, the wall time, and the
OpenFOAM version.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

import numpy as np
from common import scene, write_result

#: (dx [m], nu0 / (eta_p / rho), maxDeltaT [s]) of the default runs
CASES = ((0.005, 1000.0, 2e-3), (0.0025, 1000.0, 2e-3),
         (0.005, 10000.0, 2e-3), (0.005, 1000.0, 5e-4))

#: the channel's ceiling is a wall from the gate to this fraction of the
#: channel's length and open beyond it, where the material never reaches
#: the ceiling: the air the concrete displaces leaves there
VENT = 0.5

HEADER = """FoamFile
{
    version 2.0;
    format ascii;
    class %s;
    object %s;
}
"""


def material(tau_y=None):
    """Box and material of the L-flow scene's defaults (``tau_y``: another
    yield stress [Pa], 0 for the Newtonian control)."""
    app = scene('l_flow')
    o = app.options
    return dict(wh=o.hopper_width, hh=o.hopper_height, hf=o.fill_height,
                hc=o.channel_height, lc=o.channel_length,
                rho=app.scheme.rho0,
                tau_y=app.scheme.tau_y if tau_y is None else tau_y,
                eta_p=app.scheme.eta_p, g=app.g)


def cells(length, dx):
    n = int(round(length / dx))
    if abs(n * dx - length) > 1e-9:
        raise SystemExit('error: dx = %g m does not divide %g m' % (dx, length))
    return n


def block_mesh(m, dx):
    """blockMeshDict: hopper foot A, hopper B above it, channel C."""
    wh, hc, hh, L = m['wh'], m['hc'], m['hh'], m['wh'] + m['lc']
    xv = wh + VENT * m['lc']
    # 0-2: floor, 3-5: ceiling, 6-7: hopper top, 8-9: floor and ceiling
    # at the vent's start
    pts = [(0, 0), (wh, 0), (L, 0), (0, hc), (wh, hc), (L, hc), (0, hh),
           (wh, hh), (xv, 0), (xv, hc)]
    n = len(pts)
    verts = ' '.join('(%r %r 0)' % p for p in pts) + ' ' + \
        ' '.join('(%r %r %r)' % (p[0], p[1], dx) for p in pts)
    nw, nc, nh = cells(wh, dx), cells(hc, dx), cells(hh - hc, dx)
    n1, n2 = cells(xv - wh, dx), cells(L - xv, dx)

    def hexa(a, b, c, d, nx, ny):
        return 'hex (%d %d %d %d %d %d %d %d) (%d %d 1) simpleGrading (1 1 1)' % (
            a, b, c, d, a + n, b + n, c + n, d + n, nx, ny)

    def face(a, b):            # the side face through points a, b
        return '(%d %d %d %d)' % (a, a + n, b + n, b)

    def flat(a, b, c, d):      # a block's faces at z = 0 and z = dx
        return '(%d %d %d %d) (%d %d %d %d)' % (a, d, c, b, a + n, b + n,
                                                c + n, d + n)
    blocks = [((0, 1, 4, 3), nw, nc), ((3, 4, 7, 6), nw, nh),
              ((1, 8, 9, 4), n1, nc), ((8, 2, 5, 9), n2, nc)]
    walls = [face(0, 3), face(3, 6),                  # back wall
             face(1, 0), face(8, 1), face(2, 8),      # floor
             face(4, 7), face(5, 2),                  # hopper front, end
             face(9, 4)]                              # closed ceiling
    atmosphere = [face(7, 6), face(5, 9)]     # hopper top, the vent
    return (HEADER % ('dictionary', 'blockMeshDict') + """
convertToMeters 1;
vertices (%s);
blocks (%s);
edges ();
boundary
(
    walls { type wall; faces (%s); }
    atmosphere { type patch; faces (%s); }
    frontAndBack { type empty; faces (%s); }
);
mergePatchPairs ();
""" % (verts, ' '.join(hexa(*v, nx, ny) for v, nx, ny in blocks),
       ' '.join(walls), ' '.join(atmosphere),
       ' '.join(flat(*v) for v, _, _ in blocks)))


def fields():
    """0/U, 0/p_rgh, 0/alpha.water."""
    def field(cls, name, dim, internal, wall, atm):
        return HEADER % (cls, name) + """
dimensions %s;
internalField uniform %s;
boundaryField
{
    walls { %s }
    atmosphere { %s }
    frontAndBack { type empty; }
}
""" % (dim, internal, wall, atm)
    return {
        'U': field('volVectorField', 'U', '[0 1 -1 0 0 0 0]', '(0 0 0)',
                   'type noSlip;', 'type pressureInletOutletVelocity; '
                   'value uniform (0 0 0);'),
        'p_rgh': field('volScalarField', 'p_rgh', '[1 -1 -2 0 0 0 0]', '0',
                       'type fixedFluxPressure; value uniform 0;',
                       'type totalPressure; p0 uniform 0; value uniform 0;'),
        'alpha.water': field('volScalarField', 'alpha.water',
                             '[0 0 0 0 0 0 0]', '0', 'type zeroGradient;',
                             'type inletOutlet; inletValue uniform 0; '
                             'value uniform 0;'),
    }


def constant(m, nu0_factor):
    k = m['eta_p'] / m['rho']
    return {
        'g': HEADER % ('uniformDimensionedVectorField', 'g') +
        'dimensions [0 1 -2 0 0 0 0];\nvalue (0 %r 0);\n' % (-m['g']),
        'turbulenceProperties': HEADER % ('dictionary', 'turbulenceProperties')
        + 'simulationType laminar;\n',
        'transportProperties': HEADER % ('dictionary', 'transportProperties')
        + """
phases (water air);
water
{
    transportModel HerschelBulkley;
    HerschelBulkleyCoeffs
    {
        k [0 2 -1 0 0 0 0] %r;
        n [0 0 0 0 0 0 0] 1;
        tau0 [0 2 -2 0 0 0 0] %r;
        nu0 [0 2 -1 0 0 0 0] %r;
    }
    rho %r;
}
air
{
    transportModel Newtonian;
    nu 1.48e-05;
    rho 1;
}
sigma 0;
""" % (k, m['tau_y'] / m['rho'], nu0_factor * k, m['rho'])}


def system(m, tf, write, max_dt):
    return {
        'controlDict': HEADER % ('dictionary', 'controlDict') + """
application interFoam;
startFrom startTime;
startTime 0;
stopAt endTime;
endTime %r;
deltaT 1e-4;
writeControl adjustable;
writeInterval %r;
purgeWrite 0;
writeFormat ascii;
writePrecision 7;
writeCompression off;
timeFormat general;
timePrecision 6;
runTimeModifiable no;
adjustTimeStep yes;
maxCo 0.5;
maxAlphaCo 0.5;
maxDeltaT %r;
""" % (tf, write, max_dt),
        'fvSchemes': HEADER % ('dictionary', 'fvSchemes') + """
ddtSchemes { default Euler; }
gradSchemes { default Gauss linear; }
divSchemes
{
    div(rhoPhi,U) Gauss linearUpwind grad(U);
    div(phi,alpha) Gauss vanLeer;
    div(phirb,alpha) Gauss linear;
    div(((rho*nuEff)*dev2(T(grad(U))))) Gauss linear;
}
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
""",
        'fvSolution': HEADER % ('dictionary', 'fvSolution') + """
solvers
{
    "alpha.water.*"
    {
        nAlphaCorr 2; nAlphaSubCycles 1; cAlpha 1; MULESCorr yes;
        nLimiterIter 5; solver smoothSolver; smoother symGaussSeidel;
        tolerance 1e-8; relTol 0;
    }
    "pcorr.*" { solver GAMG; smoother DIC; tolerance 1e-6; relTol 0; }
    p_rgh { solver GAMG; smoother DIC; tolerance 1e-7; relTol 0.01; }
    p_rghFinal { $p_rgh; relTol 0; }
    "(U|UFinal)" { solver PBiCGStab; preconditioner DILU; tolerance 1e-9;
                   relTol 0; }
}
PIMPLE
{
    momentumPredictor yes; nOuterCorrectors 1; nCorrectors 3;
    nNonOrthogonalCorrectors 0;
}
relaxationFactors { equations { ".*" 1; } }
""",
        'setFieldsDict': HEADER % ('dictionary', 'setFieldsDict') + """
defaultFieldValues ( volScalarFieldValue alpha.water 0 );
regions
(
    boxToCell { box (0 0 -1) (%r %r 1);
                fieldValues ( volScalarFieldValue alpha.water 1 ); }
);
""" % (m['wh'], m['hf']),
    }


def write_case(path, m, dx, tf, nu0_factor, write, max_dt):
    files = {'system/blockMeshDict': block_mesh(m, dx)}
    files.update({'0/' + k: v for k, v in fields().items()})
    files.update({'constant/' + k: v
                  for k, v in constant(m, nu0_factor).items()})
    files.update({'system/' + k: v
                  for k, v in system(m, tf, write, max_dt).items()})
    for name, text in files.items():
        os.makedirs(os.path.join(path, os.path.dirname(name)), exist_ok=True)
        with open(os.path.join(path, name), 'w') as f:
            f.write(text)


def foam(path, *cmd):
    """Run an OpenFOAM utility in the case ``path``; its log kept there."""
    env = dict(os.environ, WM_PROJECT_DIR=os.environ.get(
        'WM_PROJECT_DIR', '/usr/share/openfoam'))
    log = os.path.join(path, 'log.' + cmd[0])
    with open(log, 'w') as f:
        p = subprocess.run(list(cmd), cwd=path, stdout=f,
                           stderr=subprocess.STDOUT, env=env)
    if p.returncode != 0:
        with open(log) as f:
            tail = f.read().strip().splitlines()[-5:]
        raise RuntimeError('%s failed in %s: %s' % (cmd[0], path,
                                                    ' | '.join(tail)))


def read_field(fname):
    """The internalField of an ascii OpenFOAM field file, as an array
    ((n,) scalars or (n, 3) vectors)."""
    with open(fname) as f:
        text = f.read()
    m = re.search(r'internalField\s+nonuniform\s+List<(\w+)>\s*(\d+)\s*\(',
                  text)
    if m is None:
        raise ValueError('%s: no nonuniform ascii internalField' % fname)
    n = int(m.group(2))
    body = text[m.end():]
    body = body[:body.index('\n)')]
    if m.group(1) == 'vector':
        vals = np.array(body.replace('(', ' ').replace(')', ' ').split(),
                        float).reshape(n, 3)
    else:
        vals = np.array(body.split(), float)
    if len(vals) != n:
        raise ValueError('%s: %d values, expected %d' % (fname, len(vals), n))
    return vals


def column_front(C, alpha, dx, x0):
    """The front of the concrete beyond ``x0`` [m]: walking along the
    columns of cells from x0, the first whose concrete depth sum(alpha) dy
    is below dx / 2, placed linearly between it and the column before."""
    ix = np.floor(C[:, 0] / dx + 1e-6).astype(int)
    depth = np.bincount(ix, alpha) * dx
    xc = (np.arange(len(depth)) + 0.5) * dx
    k0 = int(round(x0 / dx))
    below = np.where(depth[k0:] < 0.5 * dx)[0]
    if not len(below):
        return float(xc[-1] + 0.5 * dx)
    k = k0 + below[0]
    if k == k0:
        return float(x0)
    d0, d1 = depth[k - 1], depth[k]
    return float(xc[k - 1] + (d0 - 0.5 * dx) / (d0 - d1) * dx)


def extract(path, m, dx):
    """(t, L-flow value [m], concrete area [m^2]) at every written time."""
    C = read_field(os.path.join(path, '0', 'C'))
    times = sorted((d for d in os.listdir(path)
                    if re.fullmatch(r'[0-9.eE+-]+', d) and
                    os.path.exists(os.path.join(path, d, 'alpha.water'))),
                   key=float)
    out = []
    for d in times:
        if float(d) > 0:
            a = read_field(os.path.join(path, d, 'alpha.water'))
        else:            # setFields' box, uniform until the first write
            a = np.where((C[:, 0] < m['wh']) & (C[:, 1] < m['hf']), 1.0, 0.0)
        out.append((float(d), column_front(C, a, dx, m['wh']) - m['wh'],
                    float(a.sum() * dx * dx)))
    return out


def wall_time(path):
    """The solver's last ClockTime [s] in log.interFoam."""
    with open(os.path.join(path, 'log.interFoam')) as f:
        clock = re.findall(r'ClockTime = (\d+(?:\.\d*)?) s', f.read())
    return float(clock[-1]) if clock else None


def version():
    try:
        return subprocess.run(['dpkg-query', '-W', '-f', '${Version}',
                               'openfoam'], capture_output=True,
                              text=True).stdout.strip() or None
    except OSError:
        return None


def run_case(args):
    dx, nu0_factor, tf, write, max_dt, root, reuse, tau_y = args
    m = material(tau_y)
    path = os.path.join(root, 'lflow_dx%g_nu0-%gk_dt%g%s' % (
        dx * 1e3, nu0_factor, max_dt * 1e3,
        '' if tau_y is None else '_tau%g' % tau_y))
    if not reuse:
        shutil.rmtree(path, ignore_errors=True)
        write_case(path, m, dx, tf, nu0_factor, write, max_dt)
        foam(path, 'blockMesh')
        foam(path, 'setFields')
        foam(path, 'postProcess', '-func', 'writeCellCentres', '-time', '0')
        foam(path, 'interFoam')
    rows = extract(path, m, dx)
    t, lf, area = (list(c) for c in zip(*rows))
    return dict(dx=dx, nu0=nu0_factor * m['eta_p'] / m['rho'],
                nu0_factor=nu0_factor, max_dt=max_dt, t=t, l_flow=lf,
                area=area, area_initial=m['wh'] * m['hf'],
                wall_s=wall_time(path), case=os.path.basename(path))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--case', type=float, nargs=3, action='append',
                    metavar=('DX', 'NU0_FACTOR', 'MAX_DT'),
                    help='one run: cell size [m], nu0 over eta_p / rho, '
                    'maxDeltaT [s] (repeat for more)')
    ap.add_argument('--tau-y', type=float, default=None,
                    help='another yield stress [Pa] for every case (0: the '
                    'Newtonian control), into openfoam_lflow_tauT.json')
    ap.add_argument('--tf', type=float, default=10.0)
    ap.add_argument('--write', type=float, default=0.1)
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--keep', default=None,
                    help='write the cases here and keep them')
    ap.add_argument('--reuse', action='store_true',
                    help='read the finished cases in --keep again instead '
                    'of running them')
    a = ap.parse_args()
    if a.reuse and not a.keep:
        sys.exit('error: --reuse reads the cases of --keep DIR')
    if shutil.which('interFoam') is None and not a.reuse:
        sys.exit('error: interFoam not found; install it with '
                 '`bash run.sh setup-openfoam`')
    root = a.keep or tempfile.mkdtemp(prefix='isph_openfoam_')
    cases = a.case or CASES
    jobs = [(dx, f, a.tf, a.write, dt, root, a.reuse, a.tau_y)
            for dx, f, dt in cases]
    from concurrent.futures import ThreadPoolExecutor
    with ThreadPoolExecutor(a.jobs) as pool:
        runs = list(pool.map(run_case, jobs))
    m = material(a.tau_y)
    name = 'openfoam_lflow' + ('' if a.tau_y is None else '_tau%g' % a.tau_y)
    write_result(name, dict(
        runs=runs, material=m, openfoam=version(), solver='interFoam',
        tf=a.tf))
    if a.keep is None:
        shutil.rmtree(root, ignore_errors=True)


if __name__ == '__main__':
    main()
