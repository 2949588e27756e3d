#!/usr/bin/env python3
"""Turns one `make bench` run into tables: the issue-6 targets with their ratios, the
in-process renderer per style x model x size (each job also as a share of its draw + readback
limit), and the scaling fits. Every ratio compares figures from the same run.

  bench/report.py BUILD/bench   (reads render.json and results.kv there, writes report.md)
"""
import json
import sys
from pathlib import Path


def load_kv(path):
    kv = {}
    if path.exists():
        for line in path.read_text().splitlines():
            key, _, value = line.partition(" ")
            kv[key] = value.strip()
    return kv


def num(kv, key):
    try:
        return float(kv[key])
    except (KeyError, ValueError):
        return None


def load_render(path):
    """name -> (total ms, draw ms, readback ms, encode ms, triangles) from Google Benchmark's JSON."""
    out = {}
    for b in json.loads(path.read_text())["benchmarks"]:
        if b.get("error_occurred") or b.get("run_type") == "aggregate":
            continue
        name = b["name"].split("/min_time")[0]
        out[name] = (b["real_time"], b.get("draw_ms", 0), b.get("readback_ms", 0),
                     b.get("encode_ms", 0), b.get("triangles", 0))
    return out


def fit(xs, ys):
    """Least-squares y = a + b x."""
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx else 0.0
    return my - b * mx, b


def exponent(xs, ys):
    """k of y = c x^k, fitted in log-log space."""
    import math
    return fit([math.log(x) for x in xs], [math.log(y) for y in ys])[1]


def verdict(ok):
    return "n/a" if ok is None else ("**yes**" if ok else "**no**")


def targets(render, kv):
    rows = []
    loop = render.get("cel/wuson/512x512")
    limit = render.get("limit/cel/wuson/512x512")
    rps = num(kv, "load.16.rps")
    if loop and rps:
        inproc = 1000.0 / loop[0]
        share = rps / inproc
        extra = f"; {rps / (1000.0 / limit[0]):.0%} of the draw+readback limit ({limit[0]:.1f} ms)" if limit else ""
        rows.append(("warm server, 512x512 cel Wuson, 16 clients >= 75% of the in-process loop",
                     f"{rps:.1f} req/s vs {inproc:.1f}/s ({loop[0]:.1f} ms per image): {share:.0%}{extra}",
                     verdict(share >= 0.75)))
    p50, p99 = num(kv, "load.16.p50_ms"), num(kv, "load.16.p99_ms")
    if p50 and p99:
        rows.append(("... p99 <= 3x p50", f"p50 {p50:.1f} ms, p99 {p99:.1f} ms: {p99 / p50:.2f}x",
                     verdict(p99 <= 3 * p50)))
    cold, f3d, blender = num(kv, "peers.atelier_cold_s"), num(kv, "peers.f3d_s"), num(kv, "peers.blender_s")
    if cold and f3d:
        rows.append(("cold `atelier render` Wuson 800x600 cel <= 1/3 of f3d",
                     f"{cold:.3f} s vs f3d {f3d:.3f} s: {cold / f3d:.2f}", verdict(cold <= f3d / 3)))
    elif cold:
        rows.append(("cold `atelier render` vs f3d", f"{cold:.3f} s; f3d not installed", "n/a"))
    if cold and blender:
        rows.append((">= 40x faster than Blender EEVEE toon + Freestyle",
                     f"Blender {blender:.2f} s: {blender / cold:.1f}x", verdict(blender >= 40 * cold)))
    for style in ("phong", "cel"):
        warm = num(kv, f"peers.warm_{style}_s")
        if warm and f3d:
            look = " (f3d's own plain look)" if style == "phong" else ""
            rows.append((f"warm-server {style} request >= 30x faster than one f3d process{look}",
                         f"{warm * 1000:.1f} ms (cache miss) vs {f3d:.3f} s: {f3d / warm:.1f}x",
                         verdict(f3d >= 30 * warm)))
    hit = num(kv, "peers.warm_hit_s")
    if hit and f3d:
        rows.append(("... a repeated request (response cache)", f"{hit * 1000:.1f} ms: {f3d / hit:.0f}x", "-"))
    for name, label in (("nocache", "response cache off"), ("default", "default 128 MiB response cache")):
        a, b = num(kv, f"rss.{name}.after100_kb"), num(kv, f"rss.{name}.after10k_kb")
        if a and b:
            growth = b / a - 1
            ok = growth <= 0.05 if name == "nocache" else None
            rows.append((f"server RSS, {label}", f"{a / 1024:.1f} MB after 100 requests, {b / 1024:.1f} MB "
                         f"after 10,000 ({growth:+.1%})", verdict(ok) if ok is not None else "bounded by the cache"))
    return rows


def pipeline_targets(kv):
    """Issue 13: the catalogue batch against the warm server and f3d, its memory, turntables."""
    rows = []
    for style in ("phong", "cel", "pencil"):
        batch, server = num(kv, f"catalogue.batch_{style}_per_s"), num(kv, f"catalogue.server_{style}_per_s")
        if batch and server:
            rows.append((f"catalogue batch {style} >= 90% of the warm server on the same jobs",
                         f"{batch:.1f} vs {server:.1f} images/s: {batch / server:.0%}", verdict(batch >= 0.9 * server)))
    batch, f3d, proc = num(kv, "catalogue.batch_phong_per_s"), num(kv, "catalogue.f3d_per_s"), num(kv, "catalogue.per_process_per_s")
    if batch and f3d:
        rows.append(("catalogue batch phong >= 20x one f3d process per image",
                     f"{batch:.1f} vs {f3d:.2f} images/s: {batch / f3d:.1f}x", verdict(batch >= 20 * f3d)))
    if batch and proc:
        rows.append(("... against one `atelier render` process per image", f"{proc:.2f} images/s: {batch / proc:.1f}x", "-"))
    passes = num(kv, "passes.median_cost_pct")
    if passes is not None:
        rows.append(("all five passes cost <= 30% on top of the beauty (catalogue, phong, median of pairs)",
                     f"{passes:+.1f}%", verdict(passes <= 30)))
    start, middle, end = (num(kv, f"batch_rss.{k}_mb") for k in ("start", "middle", "end"))
    if start and middle and end:
        rows.append(("peak RSS of a 1,000-model batch stays flat", f"{start:.0f} / {middle:.0f} / {end:.0f} MB at "
                     f"10% / 50% / 90%", verdict(end <= 1.25 * start)))
    for ext in ("webp", "mp4", "gif"):
        share, total = num(kv, f"turntable.{ext}_encode_share"), num(kv, f"turntable.{ext}_total_ms")
        if share is not None and total:
            stills = num(kv, "turntable.stills_ms")
            against = f"; 36 stills in one process {stills:.0f} ms" if stills else ""
            target = ext != "gif"  # the bound names WebP and MP4; GIF is for reference
            rows.append((f"36-frame turntable to {ext}: encoding <= a fifth of the total"
                         + ("" if target else " (not a target)"),
                         f"total {total:.0f} ms, encoding {share:.0f}%{against}",
                         verdict(share <= 20) if target else "-"))
    return rows


def main():
    out_dir = Path(sys.argv[1] if len(sys.argv) > 1 else "build/bench")
    render = load_render(out_dir / "render.json")
    kv = load_kv(out_dir / "results.kv")
    lines = ["# Benchmark report", "", "Generated by bench/report.py from one `make bench` run.", ""]

    lines += ["## Targets (issue 6)", "", "| target | measured | met |", "|---|---|---|"]
    lines += [f"| {a} | {b} | {c} |" for a, b, c in targets(render, kv)]
    lines += ["", "## Targets (issue 13: pipelines)", "", "| target | measured | met |", "|---|---|---|"]
    lines += [f"| {a} | {b} | {c} |" for a, b, c in pipeline_targets(kv)]

    lines += ["", "## Load (every request a cache miss)", "", f"query: {kv.get('load.query', '?')}", "",
              "| clients | req/s | p50 ms | p90 ms | p99 ms | errors |", "|---|---|---|---|---|---|"]
    for c in (1, 4, 16, 64):
        if f"load.{c}.rps" in kv:
            lines.append(f"| {c} | {kv[f'load.{c}.rps']} | {kv[f'load.{c}.p50_ms']} | {kv[f'load.{c}.p90_ms']} | "
                         f"{kv[f'load.{c}.p99_ms']} | {kv[f'load.{c}.errors']} |")

    lines += ["", "## The limit (draw + readback only) and the in-process loop", "",
              "| job | limit ms | loop ms (draw + readback + encode) | loop / limit |", "|---|---|---|---|"]
    for name in sorted(n for n in render if n.startswith("limit/")):
        job = name[len("limit/"):]
        if job in render:
            lim, full = render[name][0], render[job][0]
            lines.append(f"| {job} | {lim:.1f} | {full:.1f} | {full / lim:.2f} |")

    lines += ["", "## In process, per style x model x size (warm, ms)", "",
              "| case | total | draw | readback | encode |", "|---|---|---|---|---|"]
    for name, (total, draw, readback, encode, _) in render.items():
        if not name.startswith("limit/"):
            lines.append(f"| {name} | {total:.1f} | {draw:.1f} | {readback:.2f} | {encode:.2f} |")

    lines += ["", "## Scaling", ""]
    styles = sorted({n.split("/")[0] for n in render if not n.startswith("limit/")})
    for style in styles:
        pts = [(s * s, render[f"{style}/knot/{s}"][1]) for s in (512, 1024, 2048) if f"{style}/knot/{s}" in render]
        if len(pts) >= 2:
            a, b = fit([p for p, _ in pts], [t for _, t in pts])
            k = exponent([p for p, _ in pts], [t for _, t in pts])
            lines.append(f"- {style}, knot, draw ms vs pixels (512-2048): {a:.1f} ms + {b * 1e6:.1f} ms per "
                         f"megapixel; as a power law, time ~ pixels^{k:.2f}")
        tri = [(render[n][4], render[n][1]) for n in (f"{style}/{m}/1024" for m in ("wuson", "knot", "engine", "sphere1m"))
               if n in render]
        if len(tri) >= 2:
            a, b = fit([t for t, _ in tri], [d for _, d in tri])
            k = exponent([t for t, _ in tri], [d for _, d in tri])
            lines.append(f"  - at 1024x1024, draw ms vs triangles (3.7k-1M): {a:.1f} ms + {b * 1e3:.2f} ms per "
                         f"thousand triangles; time ~ triangles^{k:.2f}")
    (out_dir / "report.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
