"""Open mesoshock's NetCDF files the way their users do: the CF checker (cfchecker,
with the standard name table .ci/setup installs and the local tables beside this
script) and xarray. Prints one JSON object: for each file, the checker's error and
warning counts and messages, the variables xarray finds without units, the global
attributes that hold a number as text, the file's
dimensions and coordinates, and, where the file has profiles on (time, x), the value
xarray selects at the time and position given on the command line.

usage: check_netcdf.py STANDARD_NAME_TABLE TIME X FILE...
"""

import json
import math
import os
import sys

import xarray as xr
from cfchecker.cfchecks import CFChecker

HERE = os.path.dirname(os.path.abspath(__file__))


def cf_check(path, names):
    checker = CFChecker(
        cfStandardNamesXML=names,
        cfAreaTypesXML=os.path.join(HERE, "cf-tables", "area-type-table.xml"),
        cfRegionNamesXML=os.path.join(HERE, "cf-tables", "standardized-region-list.xml"),
        silent=True,
    )
    results = checker.checker(path)
    counts = checker.get_counts(results)
    messages = []
    for where, res in [("global", results["global"])] + list(results["variables"].items()):
        for category in ("FATAL", "ERROR", "WARN"):
            messages += [f"{category} {where}: {m}" for m in res.get(category, [])]
    return {
        "errors": counts["FATAL"] + counts["ERROR"],
        "warnings": counts["WARN"],
        "messages": messages,
    }


def is_number(text):
    try:
        float(text)
        return True
    except ValueError:
        return False


def number(value):
    value = float(value)
    return None if math.isnan(value) else value


def xarray_view(path, t, x):
    with xr.open_dataset(path) as ds:
        out = {
            "dims": {k: int(v) for k, v in ds.sizes.items()},
            "coords": sorted(ds.coords),
            "without_units": sorted(
                name for name, v in ds.variables.items() if "units" not in v.attrs
            ),
            "numbers_as_text": sorted(
                name for name, v in ds.attrs.items() if isinstance(v, str) and is_number(v)
            ),
        }
        if "pressure_mixture" in ds and "x" in ds.coords:
            profile = ds["pressure_mixture"].sel(time=t, method="nearest")
            out["selected_time"] = float(profile["time"])
            point = profile.sel(x=x, method="nearest")
            out["selected_x"] = float(point["x"])
            out["selected_pressure_mixture"] = number(point)
        return out


def main():
    names, t, x, files = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4:]
    report = {}
    for path in files:
        report[path] = {"cf": cf_check(path, names), **xarray_view(path, t, x)}
    json.dump(report, sys.stdout)


if __name__ == "__main__":
    main()
