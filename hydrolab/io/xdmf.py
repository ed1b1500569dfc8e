"""XDMF 3 time series with the heavy data in HDF5 (the field's convention; ParaView and
meshio read it): ``NAME.xdmf`` holds the XML description, ``NAME.h5`` the arrays.

The XML refers to the HDF5 file by its name, so both must be written into one directory
under their final names (see :func:`hydrolab.io.outputs.publish`).

Both files are streamed level by level: each time level's arrays go to the HDF5 file and its
XML lines to the XDMF file as they are made, so that writing any number of time levels needs
no memory beyond the arrays themselves (no XML tree of the whole series is built).  Each
level's field is its own dataset ``FIELD/k`` (meshio's reader knows no hyperslabs).
"""
from __future__ import annotations

from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from ..fem.elements import ELEMENTS
from .signals import checkpoint, signals_held

#: XDMF topology names of the meshio cell types hydrolab writes (each element's ``xdmf``)
TOPOLOGY = {el.meshio: el.xdmf for el in ELEMENTS.values() if el.xdmf}
_POINTER = 'xpointer(//Grid[@Name="mesh"]/*[self::Topology or self::Geometry])'


def _item(h5name: str, key: str, array: np.ndarray, kind: str) -> str:
    """One ``DataItem`` line referring to dataset ``key`` of ``h5name``."""
    dims = " ".join(str(d) for d in array.shape)
    return (f'<DataItem Dimensions="{dims}" Format="HDF" NumberType="{kind}" '
            f'Precision="{array.dtype.itemsize}">{h5name}:/{key}</DataItem>')


def _padded(values) -> np.ndarray:
    """A level's nodal values as float: (n,) kept, (n, k) padded to (n, 3)."""
    v = np.asarray(values, dtype=float)
    return v if v.ndim == 1 else np.pad(v, ((0, 0), (0, 3 - v.shape[1])))


def _dataset(group, name: str, array: np.ndarray) -> None:
    """Store ``array`` (float64) as dataset ``name`` of ``group`` (an h5py group id) through
    h5py's low-level calls: a third of the high-level ``group[name] = array``'s cost, which
    counts at 10⁴ levels."""
    import h5py
    space = h5py.h5s.create_simple(array.shape)
    dataset = h5py.h5d.create(group, name.encode(), h5py.h5t.IEEE_F64LE, space)
    dataset.write(h5py.h5s.ALL, h5py.h5s.ALL, np.ascontiguousarray(array, dtype=np.float64))


def write(directory, name: str, nodes: np.ndarray, cells: np.ndarray, cell_type: str,
          times: np.ndarray, point_data: dict) -> list[Path]:
    """Write ``directory/name.xdmf`` and ``directory/name.h5``.

    ``nodes`` (n, dim) in m (padded to 3 components), ``cells`` (n_el, nen), ``cell_type``
    a meshio name, ``times`` (nt,) s, ``point_data`` {field: (nt, n) or (nt, n, k)}.
    """
    import h5py
    directory = Path(directory)
    h5name = f"{name}.h5"
    # HDF5 writes through a Python file object: a full disk or a file-size limit then raises
    # a plain OSError (HDF5's own file driver fails at its close, messily).  The object must
    # be readable too: HDF5 reads its own metadata back once a file holds a few thousand
    # datasets.  An interrupt raised inside HDF5's call back into Python would be swallowed
    # there ("Exception ignored"), so signals are held and the writing stops at the next
    # level; the signal is delivered once the files are closed
    with signals_held() as caught, open(directory / h5name, "w+b") as raw, \
            h5py.File(raw, "w") as h5, open(directory / f"{name}.xdmf", "w", encoding="utf-8") as xml:
        checkpoint()
        points = np.pad(np.asarray(nodes, dtype=float), ((0, 0), (0, 3 - nodes.shape[1])))
        topology = np.asarray(cells, dtype=np.int64)
        h5["geometry"], h5["topology"] = points, topology
        groups = {field: h5.create_group(field).id for field in point_data}
        xml.write('<?xml version=\'1.0\' encoding=\'utf-8\'?>\n'
                  '<Xdmf xmlns:xi="http://www.w3.org/2001/XInclude" Version="3.0">\n'
                  ' <Domain>\n  <Grid Name="mesh" GridType="Uniform">\n'
                  f'   <Topology TopologyType="{TOPOLOGY[cell_type]}" '
                  f'NumberOfElements="{topology.shape[0]}">\n'
                  f'    {_item(h5name, "topology", topology, "Int")}\n   </Topology>\n'
                  f'   <Geometry GeometryType="XYZ">\n'
                  f'    {_item(h5name, "geometry", points, "Float")}\n   </Geometry>\n'
                  '  </Grid>\n'
                  '  <Grid Name="TimeSeries" GridType="Collection" CollectionType="Temporal">\n')
        for k, t in enumerate(times):
            if caught:
                break
            xml.write(f'   <Grid Name="step {k}" GridType="Uniform">\n'
                      f'    <xi:include xpointer={quoteattr(_POINTER)} />\n'
                      f'    <Time Value="{float(t)!r}" />\n')
            for field, values in point_data.items():
                v = _padded(values[k])
                _dataset(groups[field], str(k), v)
                kind = "Scalar" if v.ndim == 1 else "Vector"
                xml.write(f'    <Attribute Name={quoteattr(field)} Center="Node" '
                          f'AttributeType="{kind}">\n'
                          f'     {_item(h5name, f"{field}/{k}", v, "Float")}\n'
                          '    </Attribute>\n')
            xml.write('   </Grid>\n')
        xml.write('  </Grid>\n </Domain>\n</Xdmf>\n')
    return [directory / f"{name}.xdmf", directory / h5name]
