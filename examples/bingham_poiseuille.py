"""Bingham plane Poiseuille flow: a periodic channel driven by a body force.

The scene is isph_bingham.examples.bingham_poiseuille; this file runs it the PySPH way:

    python examples/bingham_poiseuille.py [PySPH and scene options]      (-h lists them)
"""
from isph_bingham.examples import run_script

if __name__ == '__main__':
    run_script(__file__)
