"""XDMF 3 time series with the heavy data in HDF5 (the field's convention; ParaView and
meshio read it): ``NAME.xdmf`` holds the XML description, ``NAME.h5`` the arrays.

The XML refers to the HDF5 file by its name, so both must be written into one directory
under their final names (see :func:`hydrolab.io.outputs.publish`).
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

XINCLUDE = "http://www.w3.org/2001/XInclude"
ET.register_namespace("xi", XINCLUDE)
#: XDMF topology names of the meshio cell types hydrolab writes
TOPOLOGY = {"line": "Polyline", "line3": "Edge_3", "quad": "Quadrilateral",
            "quad9": "Quadrilateral_9", "triangle": "Triangle", "triangle6": "Triangle_6"}


def _item(parent, h5name: str, key: str, array: np.ndarray, kind: str) -> None:
    dims = " ".join(str(d) for d in array.shape)
    item = ET.SubElement(parent, "DataItem", Dimensions=dims, Format="HDF",
                         NumberType=kind, Precision=str(array.dtype.itemsize))
    item.text = f"{h5name}:/{key}"


def write(directory, name: str, nodes: np.ndarray, cells: np.ndarray, cell_type: str,
          times: np.ndarray, point_data: dict) -> list[Path]:
    """Write ``directory/name.xdmf`` and ``directory/name.h5``.

    ``nodes`` (n, dim) in m (padded to 3 components), ``cells`` (n_el, nen), ``cell_type``
    a meshio name, ``times`` (nt,) s, ``point_data`` {field: (nt, n) or (nt, n, k)}.
    """
    import h5py
    directory = Path(directory)
    h5name = f"{name}.h5"
    points = np.pad(nodes, ((0, 0), (0, 3 - nodes.shape[1])))
    root = ET.Element("Xdmf", Version="3.0")
    domain = ET.SubElement(root, "Domain")
    # HDF5 writes through a Python file object: a full disk or a file-size limit then raises
    # a plain OSError (HDF5's own file driver fails at its close, messily)
    with open(directory / h5name, "wb") as raw, h5py.File(raw, "w") as h5:
        h5["geometry"], h5["topology"] = points, cells.astype(np.int64)
        mesh = ET.SubElement(domain, "Grid", Name="mesh", GridType="Uniform")
        topo = ET.SubElement(mesh, "Topology", TopologyType=TOPOLOGY[cell_type],
                             NumberOfElements=str(cells.shape[0]))
        _item(topo, h5name, "topology", h5["topology"], "Int")
        geom = ET.SubElement(mesh, "Geometry", GeometryType="XYZ")
        _item(geom, h5name, "geometry", h5["geometry"], "Float")
        series = ET.SubElement(domain, "Grid", Name="TimeSeries", GridType="Collection",
                               CollectionType="Temporal")
        pointer = 'xpointer(//Grid[@Name="mesh"]/*[self::Topology or self::Geometry])'
        for k, t in enumerate(times):
            grid = ET.SubElement(series, "Grid", Name=f"step {k}", GridType="Uniform")
            ET.SubElement(grid, f"{{{XINCLUDE}}}include", xpointer=pointer)
            ET.SubElement(grid, "Time", Value=repr(float(t)))
            for field, values in point_data.items():
                v = np.asarray(values[k], dtype=float)
                v = v if v.ndim == 1 else np.pad(v, ((0, 0), (0, 3 - v.shape[1])))
                key = f"{field}/{k}"
                h5[key] = v
                attr = ET.SubElement(grid, "Attribute", Name=field, Center="Node",
                                     AttributeType="Scalar" if v.ndim == 1 else "Vector")
                _item(attr, h5name, key, h5[key], "Float")
    ET.indent(root)
    ET.ElementTree(root).write(directory / f"{name}.xdmf", xml_declaration=True, encoding="utf-8")
    return [directory / f"{name}.xdmf", directory / h5name]
