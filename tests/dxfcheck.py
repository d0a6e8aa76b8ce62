#!/usr/bin/env python3
"""Reads a DXF with ezdxf (an independent reader, from PyPI) and prints what tests/cli.rs
compares with the FOLD file of the same design, as one JSON object:

  version     the file's DXF version ($ACADVER)
  insunits    $INSUNITS (4 = millimetres)
  audit       the problems ezdxf's auditor finds (messages; [] for a sound file)
  layers      {name: {"color": ACI, "linetype": name}} from the LAYER table
  per layer (key "entities", by entity layer):
    count       entities (LINE, POLYLINE, LWPOLYLINE, SPLINE, ARC, CIRCLE)
    kinds       {entity type: count}
    colors      entity colours used (256 = by layer)
    length      total length, mm (polylines flattened as written; splines to 0.01 mm)
    pieces      each entity's length, sorted
    closed      entities flagged closed
    loops       connected components of the layer's lines (points joined where they meet,
                to 0.001 mm) in which every point joins exactly two lines: closed loops
    points      every vertex, [x, y]

Usage: dxfcheck.py FILE.dxf   (exit 2 when the file cannot be read)
"""
import json
import math
import sys

import ezdxf


def entity_points(e):
    """The entity's points as a polyline, and whether it closes."""
    t = e.dxftype()
    if t == "LINE":
        return [(e.dxf.start.x, e.dxf.start.y), (e.dxf.end.x, e.dxf.end.y)], False
    if t == "POLYLINE":
        return [(v.dxf.location.x, v.dxf.location.y) for v in e.vertices], e.is_closed
    if t == "LWPOLYLINE":
        return [(p[0], p[1]) for p in e.get_points("xy")], e.closed
    if t in ("SPLINE", "ARC", "CIRCLE"):
        pts = [(p.x, p.y) for p in e.flattening(0.01)]
        closed = t == "CIRCLE" or (t == "SPLINE" and e.closed)
        return pts, closed
    return None, False


def main():
    try:
        doc = ezdxf.readfile(sys.argv[1])
    except (IOError, ezdxf.DXFStructureError) as err:
        print(f"dxfcheck: cannot read {sys.argv[1]}: {err}", file=sys.stderr)
        sys.exit(2)
    auditor = doc.audit()
    out = {
        "version": doc.dxfversion,
        "insunits": doc.header.get("$INSUNITS"),
        "audit": [str(x.message) for x in auditor.errors],
        "layers": {l.dxf.name: {"color": l.dxf.color, "linetype": l.dxf.linetype} for l in doc.layers},
        "entities": {},
        "other": [],
    }
    layers = {}
    for e in doc.modelspace():
        pts, closed = entity_points(e)
        if pts is None:
            out["other"].append(e.dxftype())
            continue
        L = layers.setdefault(e.dxf.layer, {"count": 0, "kinds": {}, "colors": set(), "length": 0.0,
                                            "pieces": [], "closed": 0, "segments": [], "points": []})
        L["count"] += 1
        L["kinds"][e.dxftype()] = L["kinds"].get(e.dxftype(), 0) + 1
        L["colors"].add(e.dxf.color)
        ring = pts + [pts[0]] if closed else pts
        n = sum(math.dist(a, b) for a, b in zip(ring, ring[1:]))
        L["length"] += n
        L["pieces"].append(n)
        L["closed"] += bool(closed)
        L["points"].extend([list(p) for p in pts])
        L["segments"].extend(zip(ring, ring[1:]))
    for name, L in layers.items():
        key = lambda p: (round(p[0], 3), round(p[1], 3))
        adj = {}
        for a, b in L.pop("segments"):
            ka, kb = key(a), key(b)
            if ka == kb:
                continue
            adj.setdefault(ka, set()).add(kb)
            adj.setdefault(kb, set()).add(ka)
        seen, loops = set(), 0
        for start in adj:
            if start in seen:
                continue
            stack, comp = [start], []
            seen.add(start)
            while stack:
                p = stack.pop()
                comp.append(p)
                for q in adj[p]:
                    if q not in seen:
                        seen.add(q)
                        stack.append(q)
            loops += all(len(adj[p]) == 2 for p in comp)
        L["loops"] = loops
        L["colors"] = sorted(L["colors"])
        L["pieces"].sort()
        out["entities"][name] = L
    print(json.dumps(out))


if __name__ == "__main__":
    main()
