#!/usr/bin/env python3
"""Compares two metrics JSON objects (closed_loop.c output and `strato simulate --json`).

Usage: compare_metrics.py A.json B.json [--rel 1e-9] [--bits | --bits-only]
Every metric key of Table 2 and the RMS errors over the second half must be present in both; numbers must agree to the relative
tolerance (0: exactly, i.e. bit for bit, since both sides print doubles that round-trip), and
"never settled" (null) must be null on both sides. With --bits both must also carry the same
"bits" object (closed_loop.c's hex of every final double); with --bits-only only that object is
compared (closed_loop.cpp prints no decimal metrics). Exit 1 on any difference.
"""
import json
import math
import sys

KEYS = ["iae_pos", "iae_att", "itae_pos", "itae_att", "ise_force", "ise_torque", "final_error",
        "settle_1m", "settle_0p1m", "peak_u", "tv_u", "rms_pos", "rms_att"]


def metrics_of(doc):
    """The object holding the metrics (top level, or nested one level down)."""
    if isinstance(doc, dict) and "iae_pos" in doc:
        return doc
    if isinstance(doc, dict):
        for v in doc.values():
            if isinstance(v, dict) and "iae_pos" in v:
                return v
    raise SystemExit("no metrics object (key iae_pos) found")


def main():
    args = sys.argv[1:]
    rel = 1e-9
    bits_only = "--bits-only" in args
    if bits_only:
        args.remove("--bits-only")
        a, b = (json.load(open(p)) for p in args)
        same = "bits" in a and a.get("bits") == b.get("bits")
        print(f"compare_metrics: bits {'equal' if same else 'DIFFER'} ({len(a.get('bits', {}))} groups)")
        sys.exit(0 if same else 1)
    want_bits = "--bits" in args
    if want_bits:
        args.remove("--bits")
    if "--rel" in args:
        i = args.index("--rel")
        rel = float(args[i + 1])
        del args[i:i + 2]
    a, b = (metrics_of(json.load(open(p))) for p in args)
    worst, problems = 0.0, []
    if want_bits:
        if "bits" not in a or "bits" not in b:
            problems.append("bits: missing")
        elif a["bits"] != b["bits"]:
            for key in sorted(set(a["bits"]) | set(b["bits"])):
                if a["bits"].get(key) != b["bits"].get(key):
                    problems.append(f"bits.{key}: {a['bits'].get(key)} vs {b['bits'].get(key)}")
    for key in KEYS:
        if key not in a or key not in b:
            problems.append(f"{key}: missing")
            continue
        va, vb = a[key], b[key]
        la = va if isinstance(va, list) else [va]
        lb = vb if isinstance(vb, list) else [vb]
        if len(la) != len(lb):
            problems.append(f"{key}: lengths {len(la)} != {len(lb)}")
            continue
        for i, (x, y) in enumerate(zip(la, lb)):
            if x is None or y is None:
                if x is not y:
                    problems.append(f"{key}[{i}]: {x} vs {y}")
                continue
            if not (math.isfinite(x) and math.isfinite(y)):
                problems.append(f"{key}[{i}]: non-finite {x} vs {y}")
                continue
            scale = max(abs(x), abs(y))
            d = abs(x - y) / scale if scale > 0 else 0.0
            worst = max(worst, d)
            if d > rel or (rel == 0 and x != y):
                problems.append(f"{key}[{i}]: {x!r} vs {y!r} (relative {d:.3g})")
    for p in problems:
        print("MISMATCH", p)
    bits_note = ", bits equal" if want_bits and not problems else ""
    print(f"compare_metrics: {len(KEYS)} metrics, largest relative difference {worst:.3g} (tolerance {rel:g}){bits_note}")
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
