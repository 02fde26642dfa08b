"""VTK output: one ``.vtp`` PolyData per dump and particle array, a ``.pvd``
time series that ParaView opens directly, and tracer pathlines.

Arrays written (SI units, docs/user_guide.md): ``velocity`` (3-vector,
m/s), ``p`` (Pa), ``rho`` (kg/m^3), ``n`` (1/m^dim), ``eta_eff`` (Pa s),
``Pi`` (1/s^2), ``yielded`` (0/1), ``layer``, ``tracer``, ``surf``, ``pid``
and ``kind`` (0 fluid, 1 boundary, 2 wall). On boundary and wall arrays
``velocity`` is the no-slip ghost velocity. Strided properties (PPE rows,
tensors) are left out. Every file is written under a temporary name and
renamed, so an interrupted run leaves complete files only.
"""
import os
import xml.etree.ElementTree as ET

import numpy as np

SCALARS = ('p', 'rho', 'n', 'm', 'h', 'eta_eff', 'Pi', 'yielded', 'layer',
           'tracer', 'surf', 'pid', 'n_ref')
KINDS = {'fluid': 0, 'boundary': 1, 'wall': 2}


def _atomic_save(mesh, path):
    root, ext = os.path.splitext(path)
    tmp = root + '.part' + ext
    # uncompressed binary: 2.5x faster to write than zlib, and ParaView
    # reads it the same
    mesh.save(tmp, binary=True, compression=None)
    os.replace(tmp, path)


def particles_to_polydata(pa):
    """PolyData of a PySPH particle array (real particles only)."""
    import pyvista as pv
    n = pa.get_number_of_particles(real=True) if hasattr(
        pa, 'get_number_of_particles') else len(pa.x)
    pts = np.column_stack([pa.x[:n], pa.y[:n], pa.z[:n]]).astype(float)
    mesh = pv.PolyData(pts)
    mesh.point_data['velocity'] = np.column_stack(
        [pa.u[:n], pa.v[:n], pa.w[:n]]).astype(float)
    props = pa.properties if hasattr(pa, 'properties') else {}
    for name in SCALARS:
        if name in props:
            mesh.point_data[name] = np.asarray(pa.get(name)[:n])
    mesh.point_data['kind'] = np.full(n, KINDS.get(pa.name, 3), dtype=np.int32)
    return mesh


def vtp_name(stem, array_name, count):
    return '%s_%s_%06d.vtp' % (stem, array_name, count)


def write_pvd(path, entries):
    """``entries``: list of (time, part, relative file). Atomic write."""
    root = ET.Element('VTKFile', type='Collection', version='0.1')
    coll = ET.SubElement(root, 'Collection')
    parts = sorted({p for _, p, _ in entries})
    for t, part, fname in sorted(entries, key=lambda e: (e[0], e[1])):
        ET.SubElement(coll, 'DataSet', timestep=repr(float(t)),
                      part=str(parts.index(part)), name=part, file=fname)
    tmp = path + '.part'
    ET.ElementTree(root).write(tmp, xml_declaration=True, encoding='utf-8')
    os.replace(tmp, path)


class VTKWriter:
    """Writes the arrays of each dump into ``<output_dir>/vtk`` and keeps
    ``<stem>.pvd`` up to date after every dump."""

    def __init__(self, output_dir, stem, keep_until=None):
        """``keep_until``: a restart time; the entries of an existing
        ``.pvd`` up to that time are kept (a fresh run replaces it)."""
        self.dir = os.path.join(output_dir, 'vtk')
        self.stem = stem
        self.entries = []
        os.makedirs(self.dir, exist_ok=True)
        if keep_until is not None and os.path.exists(self.pvd_path):
            self.entries = [(t, part, os.path.basename(f)) for t, part, f in
                            read_pvd(self.pvd_path)
                            if t <= keep_until * (1 + 1e-12)]

    @property
    def pvd_path(self):
        return os.path.join(self.dir, self.stem + '.pvd')

    def write(self, arrays, t, count):
        """A .vtp per array of ``arrays`` (None: nothing, as on the ranks
        other than the first of a parallel run), the .pvd after them."""
        if arrays is None:
            return
        for pa in arrays:
            fname = vtp_name(self.stem, pa.name, count)
            _atomic_save(particles_to_polydata(pa), os.path.join(self.dir, fname))
            self.entries = [e for e in self.entries if e[2] != fname]
            self.entries.append((t, pa.name, fname))
        write_pvd(self.pvd_path, self.entries)


def convert(output_dir, stem=None):
    """Convert the PySPH output files of a run directory to VTK.

    Returns the path of the ``.pvd`` file.
    """
    import glob
    from collections import Counter
    from pysph.solver.utils import get_files, load
    if stem is None:
        names = [os.path.basename(f).rsplit('_', 1)[0] for ext in
                 ('npz', 'hdf5') for f in
                 glob.glob(os.path.join(output_dir, '*_[0-9]*.' + ext))]
        if not names:
            raise FileNotFoundError('no PySPH output files in %s' % output_dir)
        stem = Counter(names).most_common(1)[0][0]
    files = get_files(output_dir, fname=stem)
    if not files:
        raise FileNotFoundError('no PySPH output files in %s' % output_dir)
    w = VTKWriter(output_dir, stem)
    for f in files:
        data = load(f)
        sd = data['solver_data']
        w.write(list(data['arrays'].values()), sd['t'], sd['count'])
    return w.pvd_path


def write_pathlines(path, x, y, ids, **arrays):
    """Polylines, one per tracer: ``x, y`` have shape (n_times, n_tracers)."""
    import pyvista as pv
    x, y = np.asarray(x), np.asarray(y)
    nt, ntr = x.shape
    pts = np.column_stack([x.T.ravel(), y.T.ravel(), np.zeros(nt * ntr)])
    lines = np.hstack([[nt] + list(range(k * nt, (k + 1) * nt))
                       for k in range(ntr)])
    mesh = pv.PolyData(pts, lines=lines)
    mesh.cell_data['tracer'] = np.asarray(ids)
    for k, v in arrays.items():
        mesh.cell_data[k] = np.asarray(v)
    _atomic_save(mesh, path)
    return path


def read_pvd(path):
    """[(time, part name, absolute file)] of a .pvd file, in file order."""
    root = ET.parse(path).getroot()
    base = os.path.dirname(path)
    return [(float(d.get('timestep')), d.get('name'),
             os.path.join(base, d.get('file'))) for d in root.iter('DataSet')]
