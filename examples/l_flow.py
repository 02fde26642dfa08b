"""L-flow test of fresh concrete: the paper's scene.

The scene is isph_bingham.examples.l_flow; this file runs it the PySPH way:

    python examples/l_flow.py [PySPH and scene options]      (-h lists them)
"""
from isph_bingham.examples import run_script

if __name__ == '__main__':
    run_script(__file__)
