#!/usr/bin/env bash
# One entry point that does its own set-up on a fresh machine.
#   bash run.sh main   install, then run the L-flow test with its pictures
#   bash run.sh test   install, then run the default test suite
#   bash run.sh setup-openfoam   optional: OpenFOAM (Debian's package), for
#                      the reference runs of benchmarks/openfoam_lflow.py
set -euo pipefail
cd "$(dirname "$0")"
PY=${PYTHON:-python3}

setup() {
    # pip skips what is already there; the first time it builds PySPH (~3 min)
    "$PY" -m pip install --quiet --disable-pip-version-check -e '.[test]'
}

case "${1:-}" in
    main)
        setup
        # The L-flow test at the paper's material, default settings, to
        # rest (README: steps and time loop; --paper for the paper's own
        # settings), then a PyVista picture
        "$PY" -m isph_bingham.cli run l_flow -d l_flow_output "${@:2}"
        "$PY" -m isph_bingham.cli view l_flow_output --scalar layer
        echo "pictures, results.json and vtk/l_flow.pvd in l_flow_output/"
        ;;
    test)
        setup
        set +e
        "$PY" -m pytest -m 'not slow' tests "${@:2}"
        rc=$?
        set -e
        if [ "$rc" -eq 5 ]; then
            echo 'error: pytest collected no tests' >&2
            exit 1
        fi
        exit "$rc"
        ;;
    setup-openfoam)
        # interFoam and its utilities from Debian (root, as on these
        # machines); nothing of the product needs them
        apt-get update -qq
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq openfoam
        WM_PROJECT_DIR=/usr/share/openfoam interFoam -help > /dev/null
        echo "interFoam $(dpkg-query -W -f '${Version}' openfoam) installed"
        ;;
    *)
        echo 'usage: bash run.sh main|test|setup-openfoam [options]' >&2
        exit 2
        ;;
esac
