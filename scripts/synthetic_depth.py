#!/usr/bin/env python3
"""A synthetic depth raster for a water region (make demo, issue 22): depth growing with
the distance from the coast, so that a model grid's depths can be shown without a real DEM.

  synthetic_depth.py REGION OUT.tif [--cell C] [--shelf D0] [--slope S] [--max DMAX]

REGION is any polygon file GDAL reads (paraquad info ... -o region.geojson writes one);
OUT.tif a one-band Float32 GeoTIFF in the region's CRS, cells C wide (default 2 000 m),
over the region's bounding box with a margin of 4 cells. Every cell holds
depth = min(DMAX, D0 + S * d) metres (positive down), d the distance from the cell's centre
to the nearest cell outside the water (gdal.ComputeProximity on the rasterised region):
D0 = 2 m at the coast, S = 0.01 (1 m per 100 m), DMAX = 3 500 m by default. Land cells
hold D0 too, so that a coastal node whose cell is land still gets a depth.
"""
import argparse
import sys

import numpy as np
from osgeo import gdal, ogr

gdal.UseExceptions()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("region")
    ap.add_argument("out")
    ap.add_argument("--cell", type=float, default=2000.0)
    ap.add_argument("--shelf", type=float, default=2.0)
    ap.add_argument("--slope", type=float, default=0.01)
    ap.add_argument("--max", type=float, default=3500.0)
    a = ap.parse_args()

    src = ogr.Open(a.region)
    if src is None:
        sys.exit(f"{a.region}: GDAL cannot read it")
    layer = src.GetLayer(0)
    x0, x1, y0, y1 = layer.GetExtent()
    margin = 4 * a.cell
    x0, y0, x1, y1 = x0 - margin, y0 - margin, x1 + margin, y1 + margin
    nx, ny = int(np.ceil((x1 - x0) / a.cell)), int(np.ceil((y1 - y0) / a.cell))
    mem = gdal.GetDriverByName("MEM")
    water = mem.Create("", nx, ny, 1, gdal.GDT_Byte)
    water.SetGeoTransform((x0, a.cell, 0.0, y1, 0.0, -a.cell))
    srs = layer.GetSpatialRef()
    if srs is not None:
        water.SetProjection(srs.ExportToWkt())
    gdal.RasterizeLayer(water, [1], layer, burn_values=[1])
    distance = mem.Create("", nx, ny, 1, gdal.GDT_Float32)
    distance.SetGeoTransform(water.GetGeoTransform())
    distance.SetProjection(water.GetProjection())
    gdal.ComputeProximity(water.GetRasterBand(1), distance.GetRasterBand(1),
                          ["VALUES=0", "DISTUNITS=GEO"])
    d = distance.GetRasterBand(1).ReadAsArray().astype(np.float64)
    inside = water.GetRasterBand(1).ReadAsArray() == 1
    depth = np.where(inside, np.minimum(a.max, a.shelf + a.slope * d), a.shelf)
    out = gdal.GetDriverByName("GTiff").Create(a.out, nx, ny, 1, gdal.GDT_Float32,
                                               ["COMPRESS=DEFLATE"])
    out.SetGeoTransform(water.GetGeoTransform())
    out.SetProjection(water.GetProjection())
    out.GetRasterBand(1).WriteArray(depth.astype(np.float32))
    out.FlushCache()
    print(f"{a.out}: {nx} x {ny} cells of {a.cell:g}, depth {depth.min():.4g} to "
          f"{depth.max():.4g} m")
    return 0


if __name__ == "__main__":
    sys.exit(main())
