"""An XDMF file read by libXdmf3, the XDMF library behind ParaView's and
VTK's Xdmf3 readers (Debian package libxdmf3), through its C interface
(ctypes). Debian 12's VTK 9.1 is built without its XDMF module and its
python3-xdmf does not load (undefined symbols), so this is the way a Debian
machine reads XDMF with the library ParaView uses.
The serial build is loaded: it links the HDF5 library h5py uses, so both can
be in one process."""
import ctypes
import os
import sysconfig

import numpy as np

_DIR = os.path.join("/usr/lib", sysconfig.get_config_var("MULTIARCH") or "x86_64-linux-gnu", "xdmf", "serial")
_P, _UINT, _INT, _STATUS = ctypes.c_void_p, ctypes.c_uint, ctypes.c_int, ctypes.POINTER(ctypes.c_int)
try:  # libXdmfCore first, so that libXdmf's dependency on it is this build
    _core = ctypes.CDLL(os.path.join(_DIR, "libXdmfCore.so.3"))
    _lib = ctypes.CDLL(os.path.join(_DIR, "libXdmf.so.3"))
except OSError as e:
    raise ImportError(f"libXdmf3 not found ({e}): install the Debian package libxdmf3 (scripts/install-deps.sh)")


def _fn(lib, name, restype, *argtypes):
    f = getattr(lib, name)
    f.restype, f.argtypes = restype, list(argtypes)
    return f


# Every handle is an XdmfItem*; each C function casts it to its own class.
_reader_new = _fn(_lib, "XdmfReaderNew", _P)
_reader_read = _fn(_lib, "XdmfReaderRead", _P, _P, ctypes.c_char_p, _STATUS)
_domain_collections = _fn(_lib, "XdmfDomainGetNumberGridCollections", _UINT, _P)
_domain_collection = _fn(_lib, "XdmfDomainGetGridCollection", _P, _P, _UINT)
_collection_name = _fn(_lib, "XdmfGridCollectionGetName", ctypes.c_char_p, _P)
_collection_collections = _fn(_lib, "XdmfGridCollectionGetNumberGridCollections", _UINT, _P)
_collection_collection = _fn(_lib, "XdmfGridCollectionGetGridCollection", _P, _P, _UINT)
_collection_time = _fn(_lib, "XdmfGridCollectionGetTime", _P, _P)
_collection_grids = _fn(_lib, "XdmfGridCollectionGetNumberUnstructuredGrids", _UINT, _P)
_collection_grid = _fn(_lib, "XdmfGridCollectionGetUnstructuredGrid", _P, _P, _UINT)
_time_value = _fn(_lib, "XdmfTimeGetValue", ctypes.c_double, _P)
_grid_name = _fn(_lib, "XdmfUnstructuredGridGetName", ctypes.c_char_p, _P)
_grid_topology = _fn(_lib, "XdmfUnstructuredGridGetTopology", _P, _P)
_grid_geometry = _fn(_lib, "XdmfUnstructuredGridGetGeometry", _P, _P)
_grid_attributes = _fn(_lib, "XdmfUnstructuredGridGetNumberAttributes", _UINT, _P)
_grid_attribute = _fn(_lib, "XdmfUnstructuredGridGetAttribute", _P, _P, _UINT)
_topology_elements = _fn(_lib, "XdmfTopologyGetNumberElements", _UINT, _P, _STATUS)
_attribute_name = _fn(_lib, "XdmfAttributeGetName", ctypes.c_char_p, _P)
_attribute_type = _fn(_lib, "XdmfAttributeGetType", _INT, _P)
_attribute_center = _fn(_lib, "XdmfAttributeGetCenter", _INT, _P)
_CELL, _NODE = _fn(_lib, "XdmfAttributeCenterCell", _INT)(), _fn(_lib, "XdmfAttributeCenterNode", _INT)()
_geometry_points = _fn(_lib, "XdmfGeometryGetNumberPoints", _UINT, _P)
_COMPONENTS = {_fn(_lib, f"XdmfAttributeType{k}", _INT)(): c for k, c in
               (("Scalar", 1), ("Vector", 3), ("Tensor6", 6), ("Tensor", 9), ("GlobalId", 1))}
_array_read = _fn(_core, "XdmfArrayRead", None, _P, _STATUS)
_array_release = _fn(_core, "XdmfArrayRelease", None, _P)
_array_size = _fn(_core, "XdmfArrayGetSize", _UINT, _P)
_array_dimensions = _fn(_core, "XdmfArrayGetDimensionsString", ctypes.c_char_p, _P)
_array_type = _fn(_core, "XdmfArrayGetArrayType", _INT, _P, _STATUS)
_array_storage = _fn(_core, "XdmfArrayGetValuesInternal", _P, _P)
_DTYPES = {_fn(_core, f"XdmfArrayType{k}", _INT)(): np.dtype(t) for k, t in
           (("Int8", "i1"), ("Int16", "i2"), ("Int32", "i4"), ("Int64", "i8"), ("UInt8", "u1"), ("UInt16", "u2"),
            ("UInt32", "u4"), ("Float32", "f4"), ("Float64", "f8"))}
_SUCCESS = 1  # XDMF_SUCCESS of XdmfError.hpp


def _checked(what, call, *args):
    status = ctypes.c_int(_SUCCESS)
    out = call(*args, ctypes.byref(status))
    if status.value != _SUCCESS:
        raise RuntimeError(f"libXdmf3: {what} failed")
    return out


def _values(array, what):
    """An XDMF array's values (its heavy data read: HDF5, hyperslabs,
    functions) as float64, shaped by the dimensions it has after reading."""
    _checked(f"reading {what}", _array_read, array)
    n = _array_size(array)
    dims = [int(d) for d in _array_dimensions(array).split()]
    if n != int(np.prod(dims)):
        raise RuntimeError(f"libXdmf3: {what} holds {n} values, declared {dims}")
    dtype = _DTYPES[_checked(f"the type of {what}", _array_type, array)]
    raw = ctypes.string_at(_array_storage(array), n * dtype.itemsize)  # the array's own storage, copied
    _array_release(array)
    return np.frombuffer(raw, dtype=dtype).astype(np.float64).reshape(dims)


class Grid:
    """One unstructured grid of a step: its element count, geometry,
    topology and attributes, read on demand."""

    def __init__(self, handle):
        self._h = handle
        self.name = _grid_name(handle).decode()
        self.n_elements = _checked(f"{self.name} topology", _topology_elements, _grid_topology(handle))
        self._attributes = {}
        for i in range(_grid_attributes(handle)):
            a = _grid_attribute(handle, i)
            self._attributes[_attribute_name(a).decode()] = a

    def rows(self, attribute):
        """Rows an attribute must have: one per element (cell-centred) or per point."""
        centre = _attribute_center(attribute)
        return self.n_elements if centre == _CELL else _geometry_points(_grid_geometry(self._h)) if centre == _NODE else -1

    def attribute_names(self):
        return list(self._attributes)

    def attribute(self, name):
        """The values of an attribute, one row per element (or point) of the
        grid; its size must be that of its type (scalar, vector, tensor)."""
        a, what = self._attributes[name], f"{self.name} attribute {name}"
        v = _values(a, what)
        c = _COMPONENTS.get(_attribute_type(a))
        if c is None or v.size != self.rows(a) * c:
            raise RuntimeError(f"libXdmf3: {what} holds {v.size} values, not {c} per row of {self.rows(a)}")
        return v.reshape(-1, c) if c > 1 else v.reshape(-1)

    def points(self):
        return _values(_grid_geometry(self._h), f"{self.name} geometry").reshape(-1, 3)

    def connectivity(self):
        return _values(_grid_topology(self._h), f"{self.name} topology").astype(np.int64).reshape(self.n_elements, -1)


class TimeSeries:
    """The temporal collection of an XDMF file: [(time, {grid name: Grid})]."""

    def __init__(self, path):
        self._reader = _reader_new()  # kept: the items read live in it
        domain = _checked(f"reading {path}", _reader_read, self._reader, os.fsencode(path))
        if not domain or _domain_collections(domain) != 1:
            raise RuntimeError(f"libXdmf3: {path}: no temporal grid collection")
        series = _domain_collection(domain, 0)
        self.name = _collection_name(series).decode()
        self.steps = []
        for i in range(_collection_collections(series)):
            step = _collection_collection(series, i)
            t = _collection_time(step)
            grids = [Grid(_collection_grid(step, k)) for k in range(_collection_grids(step))]
            self.steps.append((_time_value(t) if t else None, {g.name: g for g in grids}))
