#!/usr/bin/python3
"""Reads the legacy VTK samples written by tests/tools/writeVtkSample with VTK's own reader and checks point
count, array names and values against the formulas in writeVtkSample.cpp.

Usage: read_vtk.py DIR. Exit 0 on success, 1 on a mismatch, 77 (ctest SKIP_RETURN_CODE) without python3-vtk9.
"""
import sys

try:
    import vtk
except ImportError:
    print("SKIP: python3-vtk9 not installed")
    sys.exit(77)

N = 7
ARRAYS = ["velocity", "density", "pressure", "internalEnergy", "type", "id"]
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


def close(a, b, rel=1e-6, abs_=1e-6):
    return abs(a - b) <= max(rel * abs(b), abs_)


def expected(i, dim):
    x = (0.5 + 0.25 * i, 1 - 0.125 * i, 0.1 * i if dim == 3 else 0.0)
    v = (float(i), -0.5 * i, 0.25 * i if dim == 3 else 0.0)
    rho = 1000.0 + 2 * i
    p = 1e5 * ((rho / 1000.0) ** 7 - 1)  # Tait, rho0 1000, B 1e5, gamma 7
    return x, v, rho, p, 0.01 * i, i % 2, 1000 + 3 * i


def read(path, dim, encoding):
    reader = vtk.vtkPolyDataReader()
    reader.SetFileName(path)
    reader.ReadAllScalarsOn()
    reader.ReadAllVectorsOn()
    reader.Update()
    tag = f"{path}: "
    check(reader.GetErrorCode() == 0, tag + f"reader error {reader.GetErrorCode()}")
    header = reader.GetHeader() or ""
    check("sphFoam time=0.05" in header, tag + f"title {header!r}")
    want = vtk.VTK_BINARY if encoding == "binary" else vtk.VTK_ASCII
    check(reader.GetFileType() == want, tag + f"file type {reader.GetFileType()} != {want}")
    poly = reader.GetOutput()
    check(poly.GetNumberOfPoints() == N, tag + f"{poly.GetNumberOfPoints()} points")
    check(poly.GetNumberOfVerts() == N, tag + f"{poly.GetNumberOfVerts()} vertices")
    pd = poly.GetPointData()
    names = [pd.GetArrayName(k) for k in range(pd.GetNumberOfArrays())]
    for name in ARRAYS:
        check(name in names, tag + f"array {name} missing (have {names})")
    if failures:
        return
    vel, pres, ids = pd.GetArray("velocity"), pd.GetArray("pressure"), pd.GetArray("id")
    rho, e, typ = pd.GetArray("density"), pd.GetArray("internalEnergy"), pd.GetArray("type")
    check(vel.GetNumberOfComponents() == 3, tag + "velocity components")
    check(ids.GetDataType() == vtk.VTK_INT and typ.GetDataType() == vtk.VTK_INT, tag + "id/type not int")
    check(pres.GetDataType() == vtk.VTK_FLOAT, tag + "pressure not float")
    for i in range(N):
        x, v, r, p, ei, kind, pid = expected(i, dim)
        px = poly.GetPoint(i)
        check(all(close(px[k], x[k]) for k in range(3)), tag + f"point {i}: {px} != {x}")
        vi = vel.GetTuple3(i)
        check(all(close(vi[k], v[k]) for k in range(3)), tag + f"velocity {i}: {vi} != {v}")
        check(close(rho.GetValue(i), r), tag + f"density {i}")
        check(close(pres.GetValue(i), p, rel=1e-5, abs_=1e-3), tag + f"pressure {i}: {pres.GetValue(i)} != {p}")
        check(close(e.GetValue(i), ei), tag + f"internalEnergy {i}")
        check(typ.GetValue(i) == kind, tag + f"type {i}")
        check(ids.GetValue(i) == pid, tag + f"id {i}: {ids.GetValue(i)} != {pid}")
    cell = poly.GetVerts()
    check(cell.GetNumberOfCells() == N, tag + "vertex cells")


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    d = sys.argv[1]
    for dim in (2, 3):
        for enc in ("binary", "ascii"):
            read(f"{d}/sample{dim}d_{enc}.vtk", dim, enc)
    if failures:
        for f in failures:
            print("FAIL:", f)
        return 1
    print(f"OK: {N} particles read back from 2D/3D binary and ascii legacy VTK (VTK {vtk.vtkVersion.GetVTKVersion()})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
