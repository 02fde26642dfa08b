"""Incompressible SPH with a bi-viscosity Bingham model, as a PySPH plugin."""
__version__ = '0.1.0'
