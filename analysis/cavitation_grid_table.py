#!/usr/bin/env python3
"""The paper-grid table of the cavitating liquid jets (docs/cavitation.md, "The paper grid").

Reads every point of a `focusjet sweep cases/liquid/cavitation_grid.toml -o DIR` (finished or
not: each point's summary.json) and prints one row per run, ordered by L_G then H:

    L_G, H, window reached [ms], stop, V_jet/U0 cavitating, incompressible twin over the same
    window, ratio, Ca, St

The twin is the impulsive stop of the same case (same contact-line and viscous model,
jet.compare_with_impulse), over the window the cavitating run reached
(vjet_over_U0_incompressible_same_window); the twin's own full-window value is in the last
column. Debian python3 only.

    python3 analysis/cavitation_grid_table.py DIR [--markdown]
"""
import json
import os
import re
import sys


def load_points(sweep_dir):
    pts = []
    root = os.path.join(sweep_dir, "points")
    if not os.path.isdir(root):
        sys.exit(f"error: {root} does not exist (run the sweep first)")
    for name in sorted(os.listdir(root)):
        path = os.path.join(root, name, "summary.json")
        try:
            with open(path) as f:
                s = json.load(f)
        except (OSError, ValueError):
            continue  # not finished yet
        sets = dict(o.split("=", 1) for o in s.get("overrides", []))
        try:
            s["_L"] = float(sets["scene.fill_height_m"])
            s["_H"] = float(sets["scene.drop_height_m"])
        except KeyError:
            continue
        s["_name"] = name
        pts.append(s)
    return pts


def num(s, key):
    v = s.get(key)
    return v if isinstance(v, (int, float)) and not isinstance(v, bool) else None


def describe_stop(s):
    """A short statement of why a run stopped and what the surface did there."""
    r = s.get("stop_reason", "")
    if r.startswith("reached_measurement_time"):
        return "reached"
    m = re.search(r"largest \|u\| = ([0-9.e+-]+) m/s at marker (\d+) of (\d+)", r)
    if "surface velocity blew up" in r and m:
        at_cl = int(m.group(2)) + 1 == int(m.group(3))
        a = re.search(r"liquid corner angle (\d+) deg", r)
        uz = re.search(r"u_z = ([0-9.e+-]+) m/s against", r)
        if at_cl:
            what = "contact-line velocity blow-up"
            if a:
                what += f", corner {a.group(1)} deg"
            if uz:
                v = float(uz.group(1))
                what += (", line running up the wall at " if v > 0 else
                         ", line sliding down the wall at ") + f"{abs(v):.3g} m/s"
            return what
        d = re.search(r"([0-9.e+-]+) R from the contact line\)", r)
        return (f"velocity blow-up at marker {m.group(2)} of {m.group(3)} ({float(m.group(1)):.3g} m/s"
                + (f", {float(d.group(1)):.2g} R from the contact line" if d else "") + ")")
    if "intersects itself" in r:
        side = "wall side" if "wall side" in r else ("jet side" if "jet side" in r else "surface")
        d = re.search(r"([0-9.e+-]+) R from the contact line", r)
        e = re.search(r"(\d+) elements in the fold", r)
        t = re.search(r"turning up to (\d+) deg per element", r)
        kind = "marker-scale fold" if "marker-scale" in r else "overturning"
        out = f"{kind} on the {side}"
        bits = []
        if d:
            bits.append(f"{float(d.group(1)):.2g} R from the contact line")
        if e:
            bits.append(f"{e.group(1)} elements")
        if t:
            bits.append(f"<= {t.group(1)} deg/element")
        return out + (f" ({', '.join(bits)})" if bits else "")
    if r.startswith("pinch_off"):
        return "tip pinch-off"
    return r.split(";")[0][:80]


def rows(pts):
    out = []
    for s in sorted(pts, key=lambda s: (s["_L"], s["_H"])):
        v, tw = num(s, "vjet_over_U0"), num(s, "vjet_over_U0_incompressible_same_window")
        out.append({
            "L": s["_L"] * 1e3, "H": s["_H"] * 1e3,
            "t_ms": (num(s, "t_end_s") or 0) * 1e3,
            "stop": describe_stop(s),
            "v": v, "twin": tw,
            "ratio": v / tw if v is not None and tw else None,
            "Ca": num(s, "cavitation_number"), "St": num(s, "strouhal_number"),
            "twin10": num(s, "vjet_over_U0_incompressible"),
            "status": s.get("status", ""),
        })
    return out


def fmt(x, f):
    return "-" if x is None else format(x, f)


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) >= 2 else 2
    md = "--markdown" in argv
    rs = rows(load_points(argv[1]))
    head = ["L_G [mm]", "H [mm]", "window [ms]", "stop", "V_jet/U0 cav", "twin, same window",
            "ratio", "Ca", "St", "twin, 10 ms"]
    if md:
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
    else:
        print(" ".join(f"{h:>12}" for h in head[:3]) + "  " + " ".join(
            f"{h:>12}" for h in head[4:]) + "  stop")
    for r in rs:
        cells = [fmt(r["L"], ".0f"), fmt(r["H"], ".0f"), fmt(r["t_ms"], ".2f"), r["stop"],
                 fmt(r["v"], ".4f"), fmt(r["twin"], ".4f"), fmt(r["ratio"], ".3f"),
                 fmt(r["Ca"], ".3f"), fmt(r["St"], ".3f"), fmt(r["twin10"], ".4f")]
        if md:
            print("| " + " | ".join(cells) + " |")
        else:
            print(" ".join(f"{c:>12}" for c in cells[:3]) + "  " + " ".join(
                f"{c:>12}" for c in cells[4:]) + "  " + cells[3])
    reached = sum(1 for r in rs if r["stop"] == "reached")
    print(f"\n{len(rs)} runs, {reached} reached the window, {len(rs) - reached} stopped early",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
