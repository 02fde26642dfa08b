"""isph_bingham: incompressible SPH with a bi-viscosity Bingham model on PySPH."""
import numpy
from Cython.Build import cythonize
from setuptools import Extension, find_packages, setup

# _assembly: strided rows -> CSR, orderings; _krylov: factorisations, CG
exts = [Extension('isph_bingham.' + name, ['isph_bingham/%s.pyx' % name],
                  include_dirs=[numpy.get_include()],
                  define_macros=[('NPY_NO_DEPRECATED_API',
                                  'NPY_1_7_API_VERSION')])
        for name in ('_assembly', '_krylov')]

setup(
    name='isph_bingham',
    version='0.1.0',
    description=('Incompressible SPH (ISPH) with a bi-viscosity Bingham model '
                 'for fresh concrete, as a PySPH plugin'),
    long_description=open('README.md').read(),
    long_description_content_type='text/markdown',
    license='BSD-3-Clause',
    python_requires='>=3.9',
    packages=find_packages(include=['isph_bingham', 'isph_bingham.*']),
    package_data={'isph_bingham': ['data/*.json']},
    ext_modules=cythonize(exts, language_level=3),
    install_requires=[
        'pysph>=1.0b2',   # the framework; 1.0b2 is the release that builds with Cython 3
        'compyle',
        'cython>=3.0',    # PySPH compiles the generated equations at run time
        'mako',           # PySPH's code templates
        'numpy',
        'scipy',
        'pyvista',        # VTK output and viewers
        'matplotlib',     # charts in post_process and benchmarks
        'pyamg',          # algebraic multigrid PPE solver
        'imageio',        # GIF animations of a run (PyVista's open_gif)
    ],
    # mpi: built against Debian's Open MPI, Zoltan and PETSc by
    # bash run.sh setup-mpi (a plain pip install cannot find them)
    extras_require={'test': ['pytest'],
                    'mpi': ['mpi4py>=3.1', 'pyzoltan>=1.1',
                            'petsc4py==3.18.5'],
                    'automate': ['automan']},   # python automate.py
    entry_points={'console_scripts': ['isph-bingham=isph_bingham.cli:main']},
    classifiers=['Programming Language :: Python :: 3',
                 'Topic :: Scientific/Engineering :: Physics'],
)
