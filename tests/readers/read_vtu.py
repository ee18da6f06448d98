"""Read .vtu files with VTK and with meshio, as a ParaView or Python user would, and
print what each saw as JSON: per file, the point and cell counts, each point array's
components and unit (VTK's UNITS_LABEL), the field data, and meshio's names."""
import json
import sys

import meshio
import vtk


def with_vtk(path):
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    if reader.GetErrorCode() != 0:
        raise SystemExit(f"VTK could not read {path}")
    grid = reader.GetOutput()
    data = grid.GetPointData()
    arrays = {}
    for i in range(data.GetNumberOfArrays()):
        a = data.GetArray(i)
        info = a.GetInformation()
        key = vtk.vtkDataArray.UNITS_LABEL()
        arrays[a.GetName()] = {
            "components": a.GetNumberOfComponents(),
            "units": info.Get(key) if info.Has(key) else None,
            "range": list(a.GetRange(0)),
        }
    field = grid.GetFieldData()
    fields = {
        field.GetArray(i).GetName(): field.GetArray(i).GetValue(0)
        for i in range(field.GetNumberOfArrays())
    }
    return {
        "points": grid.GetNumberOfPoints(),
        "cells": grid.GetNumberOfCells(),
        "arrays": arrays,
        "field": fields,
    }


def with_meshio(path):
    mesh = meshio.read(path)
    return {
        "points": int(mesh.points.shape[0]),
        "arrays": sorted(mesh.point_data),
        "field": {k: v.tolist()[0] for k, v in mesh.field_data.items()},
    }


print(json.dumps({p: {"vtk": with_vtk(p), "meshio": with_meshio(p)} for p in sys.argv[1:]}))
