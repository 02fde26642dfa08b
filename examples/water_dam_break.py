"""Dam break: a water column L x 2L collapses in a tank 4L wide.

The scene is isph_bingham.examples.water_dam_break; this file runs it the PySPH way:

    python examples/water_dam_break.py [PySPH and scene options]      (-h lists them)
"""
from isph_bingham.examples import run_script

if __name__ == '__main__':
    run_script(__file__)
