"""Hydrostatic tank: water at rest in an open tank, run for a long time.

The scene is isph_bingham.examples.water_at_rest; this file runs it the PySPH way:

    python examples/water_at_rest.py [PySPH and scene options]      (-h lists them)
"""
from isph_bingham.examples import run_script

if __name__ == '__main__':
    run_script(__file__)
