"""Bingham column collapse: a yield-stress column slumps against a back wall

The scene is isph_bingham.examples.bingham_collapse; this file runs it the PySPH way:

    python examples/bingham_collapse.py [PySPH and scene options]      (-h lists them)
"""
from isph_bingham.examples import run_script

if __name__ == '__main__':
    run_script(__file__)
