#!/usr/bin/env bash
# One entry point that does its own set-up on a fresh machine.
#   bash run.sh main   install, then run the L-flow test with its pictures
#   bash run.sh test   install, then run the default test suite
#   bash run.sh setup-openfoam   optional: OpenFOAM (Debian's package), for
#                      the reference runs of benchmarks/openfoam_lflow.py
#   bash run.sh setup-mpi        optional: runs on several MPI ranks
#                      (mpirun -n N python -m isph_bingham.examples.NAME)
#   bash run.sh test-mpi         the tests of those runs (needs setup-mpi)
set -euo pipefail
cd "$(dirname "$0")"
PY=${PYTHON:-python3}

setup() {
    # pip skips what is already there; the first time it builds PySPH (~3 min)
    "$PY" -m pip install --quiet --disable-pip-version-check -e '.[test]'
}

tests() {
    # pytest on the tests marked $1; collecting none (pytest's 5) fails
    set +e
    "$PY" -m pytest -m "$1" tests "${@:2}"
    local rc=$?
    set -e
    if [ "$rc" -eq 5 ]; then
        echo "error: pytest collected no tests (-m '$1')" >&2
        exit 1
    fi
    exit "$rc"
}

case "${1:-}" in
    main)
        setup
        # The L-flow test at the paper's material, default settings, to
        # rest (README: steps and time loop; --paper for the paper's own
        # settings), then a PyVista picture. --openmp: the equations'
        # loops on every core, the same history to the bit as a serial
        # run (benchmarks/main_job.py)
        "$PY" -m isph_bingham.cli run l_flow -d l_flow_output --openmp \
            "${@:2}"
        "$PY" -m isph_bingham.cli view l_flow_output --scalar layer
        echo "pictures, results.json and vtk/l_flow.pvd in l_flow_output/"
        ;;
    test)
        setup
        tests 'not slow and not mpi' "${@:2}"
        ;;
    setup-openfoam)
        # interFoam and its utilities from Debian (root, as on these
        # machines); nothing of the product needs them
        apt-get update -qq
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq openfoam
        WM_PROJECT_DIR=/usr/share/openfoam interFoam -help > /dev/null
        echo "interFoam $(dpkg-query -W -f '${Version}' openfoam) installed"
        ;;
    setup-mpi)
        # Debian's Open MPI, Zoltan and PETSc (built with hypre), then
        # mpi4py, pyzoltan and petsc4py built against them and PySPH
        # rebuilt, which compiles its parallel manager once mpi4py and
        # pyzoltan are there. The serial product needs none of it.
        apt-get update -qq
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
            --no-install-recommends openmpi-bin libopenmpi-dev \
            libtrilinos-zoltan-dev libpetsc-real3.18-dev
        setup
        export PETSC_DIR=/usr/lib/petscdir/petsc3.18/x86_64-linux-gnu-real
        export ZOLTAN_INCLUDE=/usr/include/trilinos \
            ZOLTAN_LIBRARY=/usr/lib/x86_64-linux-gnu USE_TRILINOS=1
        build=$(mktemp -d)
        # pyzoltan's metadata needs setuptools >= 77, petsc4py 3.18 (the
        # version of Debian's PETSc) one before 70: a build environment
        # each, both seeing the installed numpy, Cython and mpi4py
        "$PY" -m venv --system-site-packages "$build/new"
        "$build/new/bin/pip" install -q 'setuptools>=77' wheel
        "$PY" -m venv --system-site-packages "$build/old"
        "$build/old/bin/pip" install -q 'setuptools<70' wheel
        "$PY" -m pip install -q --disable-pip-version-check \
            --no-binary mpi4py 'mpi4py>=3.1'
        pysph=$("$PY" -c 'import pysph; print(pysph.__version__)')
        "$build/new/bin/pip" wheel -q --no-build-isolation --no-deps \
            -w "$build/w" pyzoltan==1.1.1
        # PySPH's parallel manager cimports pyzoltan's declarations, so
        # pyzoltan is installed before PySPH is built
        "$PY" -m pip install -q --disable-pip-version-check --no-deps \
            "$build"/w/pyzoltan-*.whl
        "$build/new/bin/pip" wheel -q --no-build-isolation --no-deps \
            --no-binary pysph --no-cache-dir -w "$build/w" "pysph==$pysph"
        "$build/old/bin/pip" wheel -q --no-build-isolation --no-deps \
            -w "$build/w" petsc4py==3.18.5
        "$PY" -m pip install -q --disable-pip-version-check --no-deps \
            --force-reinstall "$build"/w/*.whl
        rm -rf "$build"
        "$PY" -c 'import pysph.parallel.parallel_manager, petsc4py.PETSc'
        echo "MPI runs set up: mpirun -n 2 $PY -m isph_bingham.examples.NAME"
        ;;
    test-mpi)
        # as root Open MPI asks for these two before it starts ranks
        export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
        tests mpi "${@:2}"
        ;;
    *)
        echo 'usage: bash run.sh main|test|setup-openfoam|setup-mpi|test-mpi [options]' >&2
        exit 2
        ;;
esac
