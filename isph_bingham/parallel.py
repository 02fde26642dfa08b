"""Runs on several MPI ranks, through PySPH's parallel manager.

Under ``mpirun -n N`` PySPH's Application partitions the particles with
Zoltan (recursive coordinate bisection) and, at every neighbour update,
migrates the particles that left a rank's domain and copies to each rank
the *remote* particles of the others within a halo of twice the kernel
support (PySPH's ``--parallel-scale-factor``). A rank's arrays hold its
local particles first, then the remote ones (``tag`` 1).

What the projection step adds, owned here:

- a global numbering of the unknowns, ``prow``: the pressure system's
  members (fluid, then boundary particles) of rank r are numbered
  contiguously from the sum of the counts of the ranks before it, so that
  each rank owns a block of rows of the distributed matrix
  (:mod:`isph_bingham.petsc_system`); the particles outside the system
  (dummy walls) are numbered after all members;
- :meth:`Ranks.refresh`: the values of given properties sent again from
  each particle's owner to its remote copies, along the exchange plan
  PySPH's manager made at its last update (a remote copy is otherwise a
  snapshot taken at that update: the numbering, the free-surface flag and
  the pressure are set after it);
- global reductions for the observables (:meth:`Ranks.max`,
  :meth:`Ranks.sum`).

In a serial run :func:`ranks_of` returns None and nothing here is used.
"""
import numpy as np

from .ppe import whole


def mpi_size():
    """Number of MPI ranks of this run (1 without MPI or mpi4py)."""
    from pysph import in_parallel
    if not in_parallel():
        return 1
    from mpi4py import MPI
    return MPI.COMM_WORLD.Get_size()


def mpi_rank():
    """This process's MPI rank (0 without MPI or mpi4py)."""
    from pysph import in_parallel
    if not in_parallel():
        return 0
    from mpi4py import MPI
    return MPI.COMM_WORLD.Get_rank()


def wait_for_all():
    """Collective: every rank waits here for the others (nothing without
    MPI). Before a rank exits on an error that every rank meets, so that
    mpirun does not stop rank 0 before it has said why."""
    from pysph import in_parallel
    if in_parallel():
        from mpi4py import MPI
        MPI.COMM_WORLD.Barrier()


def ranks_of(pm):
    """The :class:`Ranks` of a PySPH parallel manager, or None (serial)."""
    return None if pm is None else Ranks(pm)


class Ranks:
    """The MPI side of a run, around PySPH's parallel manager ``pm``."""

    #: ZComm message tags of the refreshes, apart from PySPH's own
    TAG = 7000

    def __init__(self, pm):
        self.pm = pm
        # {array name: ZComm}: the exchange plan of the manager's last
        # update, made at the first refresh after it (number() clears it)
        self.plans = {}
        self.comm = pm.comm
        self.rank = self.comm.Get_rank()
        self.size = self.comm.Get_size()
        self.members_total = 0     # rows of the pressure system, all ranks
        self.members_start = 0     # this rank's first row
        self.members_local = 0     # and its number of rows

    # Numbering -------------------------------------------------------------
    def number(self, members, others):
        """Set ``prow`` on the local particles of the arrays ``members``
        (the pressure system's, in order) and ``others``, then on their
        remote copies. Returns ``(start, total)`` of the members' rows."""
        self.plans.clear()          # called after every manager update
        n_mem = [pa.get_number_of_particles(real=True) for pa in members]
        n_oth = [pa.get_number_of_particles(real=True) for pa in others]
        counts = np.array([sum(n_mem), sum(n_oth)], dtype=np.int64)
        before = np.zeros(2, dtype=np.int64)
        total = np.zeros(2, dtype=np.int64)
        from mpi4py import MPI
        self.comm.Exscan(counts, before, op=MPI.SUM)
        if self.rank == 0:
            before[:] = 0
        self.comm.Allreduce(counts, total, op=MPI.SUM)
        start = int(before[0])
        for pa, n in zip(members, n_mem):
            pa.prow[:n] = start + np.arange(n)
            start += n
        start = int(total[0] + before[1])
        for pa, n in zip(others, n_oth):
            pa.prow[:n] = start + np.arange(n)
            start += n
        self.refresh(list(members) + list(others), ['prow'])
        self.members_start, self.members_total = int(before[0]), int(total[0])
        self.members_local = int(counts[0])
        return self.members_start, self.members_total

    # Halo ------------------------------------------------------------------
    def refresh(self, arrays, props):
        """Send ``props`` of the local particles of ``arrays`` again to
        their remote copies on the other ranks (collective: every rank
        calls it with the same arrays and properties)."""
        for pa in arrays:
            local, ids, zcomm = self._plan(pa)
            for k, prop in enumerate(props):
                arr = whole(pa, prop)
                stride = pa.stride.get(prop, 1)
                if stride > 1:
                    sel = (ids[:, None] * stride +
                           np.arange(stride)[None, :]).ravel()
                else:
                    sel = ids
                send = np.ascontiguousarray(arr[sel])
                recv = arr[local * stride:(local + zcomm.nreturn) * stride]
                if len(recv) != zcomm.nreturn * stride:
                    raise RuntimeError('rank %d: array %r holds %d remote '
                                       'values of %r, not %d'
                                       % (self.rank, pa.name, len(recv),
                                          prop, zcomm.nreturn * stride))
                zcomm.set_nbytes(arr.dtype.itemsize * stride)
                zcomm.set_tag(self.TAG + 1 + k)
                zcomm.Comm_Do(send, recv)

    def _plan(self, pa):
        """``(local count, exported local ids, ZComm)`` of array ``pa``
        for the plan of the manager's last update (collective when made)."""
        if pa.name not in self.plans:
            from pyzoltan.core.zoltan_comm import ZComm
            index = {p.name: i for i, p in enumerate(self.pm.particles)}
            ex = self.pm.pa_exchanges[index[pa.name]]
            procs = ex.exportParticleProcs.get_npy_array()
            ids = ex.exportParticleLocalids.get_npy_array().astype(np.int64)
            zcomm = ZComm(self.comm, self.TAG, len(procs), procs)
            if zcomm.nreturn != int(ex.num_remote):
                raise RuntimeError(
                    'rank %d: array %r expects %d remote particles, the '
                    'exchange plan brings %d' % (self.rank, pa.name,
                                                 ex.num_remote,
                                                 zcomm.nreturn))
            self.plans[pa.name] = (int(ex.num_local), ids, zcomm)
        return self.plans[pa.name]

    # Faults ----------------------------------------------------------------
    def agree(self, error):
        """Collective: every rank hands the exception it met (or None);
        if any did, every rank raises the first one's, its message
        prefixed with that rank, so that all stop together."""
        errors = self.comm.allgather(
            None if error is None else (type(error), str(error)))
        for rank, found in enumerate(errors):
            if found is not None:
                cls, msg = found
                raise cls('rank %d: %s' % (rank, msg))

    # Reductions ------------------------------------------------------------
    def _reduce(self, value, op):
        if isinstance(value, np.ndarray):
            out = np.empty_like(value)
            self.comm.Allreduce(np.ascontiguousarray(value), out, op=op)
            return out
        return self.comm.allreduce(value, op=op)

    def max(self, value):
        """Largest ``value`` (a number, or an array element by element)."""
        from mpi4py import MPI
        return self._reduce(value, MPI.MAX)

    def sum(self, value):
        from mpi4py import MPI
        return self._reduce(value, MPI.SUM)

    def join(self, values):
        """Every rank's ``values`` (1D arrays) joined in rank order, on
        every rank."""
        return np.concatenate(self.comm.allgather(np.asarray(values)))

    # Output ----------------------------------------------------------------
    def gather(self, arrays):
        """Rank 0: the arrays' local particles of every rank, joined into
        one particle array each (the properties dumped, stride 1) in rank
        order; the other ranks: None. Collective."""
        from pysph.base.utils import get_particle_array
        out = []
        for pa in arrays:
            n = pa.get_number_of_particles(real=True)
            props = [p for p in pa.output_property_arrays
                     if pa.stride.get(p, 1) == 1]
            parts = self.comm.gather({p: pa.get(p)[:n].copy()
                                      for p in props}, root=0)
            if self.rank == 0:
                out.append(get_particle_array(name=pa.name, **{
                    p: np.concatenate([d[p] for d in parts])
                    for p in props}))
        return out if self.rank == 0 else None
