"""REPORT.md from the report document (`reproduce.build_document` plus timings).

Only formatting happens here: every number comes from the document, i.e. from the run.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from hexa_pin.families.hexa import paper

Doc = Mapping[str, Any]


def _pct(x: float | None) -> str:
    return "" if x is None else f"{100.0 * x:+.1f} %"


def _table(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return [*lines, ""]


def _verdict(check: Mapping[str, Any]) -> str:
    holds = check["holds"]
    word = "n/a" if holds is None else ("**yes**" if holds else "no")
    diff = check.get("worst_rel_diff")
    return f"{word} ({_pct(diff)})" if diff is not None else word


def _f4(values: Sequence[float]) -> str:
    return ", ".join(f"{v:.4f}" for v in values)


def render(doc: Doc) -> str:
    out: list[str] = []
    combos = list(doc["comparisons"])
    out += _header(doc)
    out += _in_short(doc, combos)
    out += _verdicts(doc, combos)
    out += _verification(doc["verify"])
    out += _table2(doc, combos)
    out += _design60(doc, combos)
    out += _variants(doc, combos)
    out += _touching(doc, combos)
    out += _runs(doc, combos)
    out += _figures(doc, combos)
    return "\n".join(out).rstrip() + "\n"


def _header(doc: Doc) -> list[str]:
    p, t = doc["preset"], doc.get("wall_time_s", {})
    times = ", ".join(f"{k} {v:.1f} s" for k, v in t.items())
    return [
        "# hexa-pin: the paper's results side by side with ours",
        "",
        f"Written by `hexa-pin reproduce` (hexa-pin {doc['hexa_pin_version']}, "
        f"{doc['created_utc']}); preset `{p['name']}`: {p['evaluations']} evaluations per "
        f"optimisation run, workspace grid {p['grid']}^3, map planes "
        f"{p['map_grid']}x{p['map_grid']}, {p['verify_poses']} poses verified, seed "
        f"{doc['seed']}; the runs check link interference for "
        f"{' and '.join(f'`{i}`' for i in doc['interference_in_runs'])} pairs.",
        f"Wall time: {times}.",
        "",
        "Every hexa-pin number below was computed by this run. The paper's numbers are "
        "quoted from the paper (Table 2 and the text on Figs. 6-13). A value *agrees* when "
        f"it is within {100 * doc['agreement_rel_tol']:.0f} % of the paper's; Δ is "
        "(ours - paper) / paper, the largest over the values compared.",
        "",
    ]


def _in_short(doc: Doc, combos: Sequence[str]) -> list[str]:
    """Plain statements: per layout-mode, which of the paper's numbers hold and which not."""
    out = ["## In short", ""]
    for c in combos:
        values = doc["checks"][c]["values"]["baseline"]
        held = [x["claim"] for x in values if x["holds"]]
        missed = [x for x in values if x["holds"] is False]
        text = "; ".join(f"{x['claim']} ({_pct(x['worst_rel_diff'])})"
                         if x["worst_rel_diff"] is not None else x["claim"] for x in missed)
        out.append(f"- **{c}** reproduces {len(held)} of {len(values)} of the paper's "
                   f"Table 2 and design-60 statements: {'; '.join(held) or 'none'}. "
                   f"Not reproduced: {text or 'none'}.")
    return [*out, ""]


def _verdict_rows(doc: Doc, combos: Sequence[str]) -> list[list[str]]:
    checks = doc["checks"]
    first = checks[combos[0]]
    rows = []
    for i, c0 in enumerate(first["values"]["baseline"]):
        rows.append([c0["claim"], c0["paper"],
                     *(_verdict(checks[c]["values"]["baseline"][i]) for c in combos)])
    for interference in doc["interference_in_runs"]:
        claims0 = first["front"].get(interference, [])
        for i, c0 in enumerate(claims0):
            cells = []
            for c in combos:
                lst = checks[c]["front"].get(interference)
                cells.append(_verdict(lst[i]) if lst else "not run")
            rows.append([f"{c0['claim']} ({interference} pairs checked)", c0["paper"], *cells])
    return rows


def _verdicts(doc: Doc, combos: Sequence[str]) -> list[str]:
    checks = doc["checks"]
    out = ["## What hexa-pin reproduces (project defaults)", "",
           "Table 2 and design 60 are scored with the project defaults; the front statements "
           "come from this run's optimisations, checking all link pairs or only the pairs the "
           "paper evidently checked.", ""]
    out += _table(["the paper's statement", "paper", *combos], _verdict_rows(doc, combos))
    out += ["Variants under which a statement holds that fails with the defaults:", ""]
    labels = {v["name"]: v["label"] for v in doc["variants"]}
    lines = []
    for c in combos:
        values = checks[c]["values"]
        for i, check in enumerate(values["baseline"]):
            if check["holds"]:
                continue
            rescue = [labels[v] for v, lst in values.items() if v != "baseline" and lst[i]["holds"]]
            if rescue:
                lines.append(f"- {c}: *{check['claim']}* holds with " + "; ".join(rescue))
    out += lines or ["- none: no single variant turns a failing statement into a holding one"]
    return [*out, ""]


def _verification(v: Mapping[str, Any]) -> list[str]:
    tol = v["tolerances"]
    rows = [
        ("J analytic vs Pinocchio", v["jacobian_max_rel_err"], tol["jacobian"]),
        ("J vs central differences", v["jacobian_fd_max_rel_err"], tol["jacobian_fd"]),
        ("M exact vs Pinocchio (S^T M S)", v["mass_exact_max_rel_err"], tol["mass_exact"]),
        ("M paper (eq. 39) vs Pinocchio", v["mass_paper_max_rel_err"], None),
        ("forward dynamics", v["forward_dynamics_max_rel_err"], tol["forward_dynamics"]),
        ("kinetic energy", v["energy_max_rel_err"], tol["energy"]),
        ("reach margins, relative to max(1, margin)", v.get("reach_max_err"),
         tol.get("reach")),
        ("joint-angle margins [rad], absolute", v.get("joint_angles_max_abs_err"),
         tol.get("joint_angles")),
        ("link clearances (coal) [m], absolute", v.get("clearances_max_abs_err"),
         tol.get("clearances")),
    ]
    rows = [r for r in rows if r[1] is not None]  # a report written before these checks
    out = ["## The analytic model against Pinocchio", "",
           f"{v['poses']} poses of the paper's design 60, {v['designs']} layout-mode(s) (those "
           f"with reachable, regular poses in the workspace; layouts {', '.join(v['layouts'])}): "
           "worst relative difference per check.", ""]
    out += _table(["check", "worst", "tolerance"],
                  [(n, f"{x:.2e}", "reported" if t is None else f"{t:.0e}") for n, x, t in rows])
    out.append("**Passed.**" if v["passed"] else "**FAILED**: " + "; ".join(v["failures"]))
    return [*out, ""]


def _table2(doc: Doc, combos: Sequence[str]) -> list[str]:
    out = ["## Table 2: the paper's designs scored by hexa-pin (project defaults)", ""]
    for c in combos:
        rows = doc["comparisons"][c]["table2"]["baseline"]
        out += [f"### {c}", ""]
        out += _table(
            ["#", "paper η_J", "ours η_J", "Δ", "paper η_M", "ours η_M", "Δ", "feasible",
             "failing"],
            [(r["rank"], f"{r['paper_eta_J']:.4f}", f"{r['eta_J']:.4f}",
              _pct(r["rel_diff_eta_J"]), f"{r['paper_eta_M']:.4f}", f"{r['eta_M']:.4f}",
              _pct(r["rel_diff_eta_M"]), "yes" if r["feasible"] else "no",
              ", ".join(r["failing"]) or "-") for r in rows])
    return out


def _design60(doc: Doc, combos: Sequence[str]) -> list[str]:
    out = ["## Design 60 over the workspace (Figs. 12-13, project defaults)", "",
           f"Paper: 1/k_J at the plane centres {_f4(paper.CENTRE_INV_KJ)}, smallest "
           f"{paper.MIN_INV_KJ:.4f} at a corner of z = 0.25 m; 1/k_M at the centres "
           f"{_f4(paper.CENTRE_INV_KM)}.", ""]
    rows = []
    for c in combos:
        s = doc["comparisons"][c]["design60"]["baseline"]
        rows.append((c, _f4(s["centre_inv_kJ"]), _f4(s["centre_inv_kM"]),
                     f"{s['min_inv_kJ']:.4f} at z = {s['min_inv_kJ_z']:.2f}, "
                     f"({s['min_inv_kJ_xy'][0]:+.3f}, {s['min_inv_kJ_xy'][1]:+.3f})",
                     _f4(s["plane_mean_inv_kJ"])))
    out += _table(["layout-mode", "1/k_J centres", "1/k_M centres", "smallest 1/k_J, at (x, y) [m]",
                   "plane means 1/k_J"], rows)
    return out


def _variants(doc: Doc, combos: Sequence[str]) -> list[str]:
    out = ["## Each candidate cause, tested", "",
           "Design 60 and the mean |Δ| over the nine Table 2 designs, under each variant "
           "(one change from the project defaults); Δ relative to the paper.", ""]
    labels = {v["name"]: (v["label"], v["candidate"]) for v in doc["variants"]}
    for c in combos:
        comp = doc["comparisons"][c]
        rows = []
        for name in comp["table2"]:
            t2, s = comp["table2"][name], comp["design60"][name]
            r60 = next(r for r in t2 if r["rank"] == paper.MAP_DESIGN_RANK)
            mj = sum(abs(r["rel_diff_eta_J"]) for r in t2) / len(t2)
            mm = sum(abs(r["rel_diff_eta_M"]) for r in t2) / len(t2)
            held = sum(bool(x["holds"]) for x in doc["checks"][c]["values"][name])
            rows.append((labels[name][0], labels[name][1], f"{r60['eta_J']:.4f}",
                         f"{r60['eta_M']:.4f}", f"{100 * mj:.1f} %", f"{100 * mm:.1f} %",
                         sum(r["feasible"] for r in t2), _f4(s["centre_inv_kJ"]),
                         _f4(s["centre_inv_kM"]), f"{s['min_inv_kJ']:.4f}",
                         f"{held}/{len(doc['checks'][c]['values'][name])}"))
        out += [f"### {c}", ""]
        out += _table(["variant", "candidate", "η_J(60)", "η_M(60)", "mean abs Δη_J",
                       "mean abs Δη_M", "feasible of 9", "1/k_J centres", "1/k_M centres",
                       "min 1/k_J", "statements holding"], rows)
    out += _effects(doc, combos)
    return out


def variant_effects(doc: Doc, combos: Sequence[str]) -> dict[str, dict[str, float]]:
    """Per variant, the largest change from the defaults over every layout-mode: of η_J and
    η_M on Table 2, of the plane-centre indices of design 60, and the feasible count."""
    out: dict[str, dict[str, float]] = {}
    for v in doc["variants"]:
        e = {"eta_J": 0.0, "eta_M": 0.0, "centre_inv_kJ": 0.0, "centre_inv_kM": 0.0,
             "feasible": 0.0, "feasible_baseline": 0.0}
        for c in combos:
            comp = doc["comparisons"][c]
            for a, b in zip(comp["table2"][v["name"]], comp["table2"]["baseline"], strict=True):
                for key in ("eta_J", "eta_M"):
                    e[key] = max(e[key], abs(a[key] - b[key]))
                e["feasible"] += bool(a["feasible"])
                e["feasible_baseline"] += bool(b["feasible"])
            sa, sb = comp["design60"][v["name"]], comp["design60"]["baseline"]
            for key in ("centre_inv_kJ", "centre_inv_kM"):
                e[key] = max(e[key], *(abs(x - y) for x, y in zip(sa[key], sb[key], strict=True)))
        out[v["name"]] = e
    return out


def _effects(doc: Doc, combos: Sequence[str]) -> list[str]:
    effects = variant_effects(doc, combos)
    n = len(combos) * len(paper.TABLE2)
    rows = [(v["label"], f"{e['eta_J']:.2e}", f"{e['eta_M']:.2e}", f"{e['centre_inv_kJ']:.2e}",
             f"{e['centre_inv_kM']:.2e}", f"{e['feasible']:.0f} of {n}")
            for v in doc["variants"] if v["name"] != "baseline"
            for e in [effects[v["name"]]]]
    base = effects["baseline"]["feasible"]
    out = ["### Size of each variant's effect (largest change from the defaults, any "
           f"layout-mode; {base:.0f} of {n} Table 2 evaluations are feasible with the defaults)",
           ""]
    return out + _table(["variant", "max abs Δη_J", "max abs Δη_M", "max abs Δ 1/k_J centres",
                         "max abs Δ 1/k_M centres", "feasible Table 2 evaluations"], rows)


def _touching(doc: Doc, combos: Sequence[str]) -> list[str]:
    out = ["## Links of design 60 closer than a link diameter in the workspace", ""]
    for c in combos:
        items = doc["comparisons"][c]["touching_links_design60"]
        if not items:
            out.append(f"- {c}: none")
            continue
        text = "; ".join(
            f"{t['link']}s {t['legs'][0]}-{t['legs'][1]} ({1000 * t['min_distance']:.1f} mm"
            f"{', checked by the paper' if t['checked_by_paper'] else ''})" for t in items)
        out.append(f"- {c}: {text}")
    return [*out, ""]


def _runs(doc: Doc, combos: Sequence[str]) -> list[str]:
    out = ["## The optimisation (Bees Algorithm, Table 1)", ""]
    rows, prow = [], []
    for name, r in doc["runs"].items():
        f = r["front"]
        rows.append((name, r["evaluations"], r["archive_size"], f"{r['hypervolume']:.5f}",
                     f"{r['wall_time_s']:.1f} s",
                     _f4(f["eta_J"]) if f else "-", _f4(f["eta_M"]) if f else "-",
                     *_twin_cells(r.get("default_algorithm"))))
        for pname, p in (f["parameters"].items() if f else ()):
            prow.append((name, pname, _f4(p["range"]), "yes" if p["near_upper_bound"] else "no",
                         "" if p["spearman_eta_J"] is None else f"{p['spearman_eta_J']:+.2f}",
                         "" if p["spearman_eta_M"] is None else f"{p['spearman_eta_M']:+.2f}"))
    rng = paper.table2_ranges()
    out += [f"Paper: {paper.FRONT_SIZE} designs, η_J {_f4(rng['eta_J'])}, "
            f"η_M {_f4(rng['eta_M'])}.", ""]
    out += [_TWIN_NOTE, ""]
    out += _table(["run", "evaluations", "front size", "hypervolume", "time",
                   "η_J range", "η_M range", "default algorithm", "its front size",
                   "its hypervolume"], rows)
    out += _selected(doc)
    if prow:
        out += ["Design parameters along our fronts (Spearman rank correlation with each index):",
                ""]
        out += _table(["run", "parameter", "range", "near upper bound", "ρ(η_J)", "ρ(η_M)"],
                      prow)
    return out


_TWIN_NOTE = (
    "Beside each run, `hexa-pin optimize`'s default algorithm (the best front measured for "
    "the budget) with the same budget, seed and settings: the part of the gap to the paper's "
    "front size that it closes is the Table 1 algorithm's convergence, not the model.")


def _twin_cells(twin: Mapping[str, Any] | None) -> tuple[str, str, str]:
    """The default-algorithm run's name, front size and hypervolume (or dashes)."""
    if twin is None:
        return ("-", "-", "-")
    return (str(twin["config"]["algorithm"]) + (" (tuned)" if twin["config"]["algorithm"]
                                                  == "bees" else ""),
            str(twin["archive_size"]), f"{twin['hypervolume']:.5f}")


def _selected(doc: Doc) -> list[str]:
    """Our fronts' rows picked as Table 2 picks the paper's, below the paper's own rows."""
    head = ["#", "η_J", "η_M", "r_B [m]", "r_P [m]", "θ_P [deg]", "l1 [m]", "l2 [m]"]

    def row(rank: Any, ej: float, em: float, g: Sequence[float]) -> list[str]:
        return [str(rank), f"{ej:.4f}", f"{em:.4f}", *(f"{v:.4f}" for v in g)]

    out = ["Table 2 of the paper, and the same picks (first three, middle three, last three, "
           "η_J ascending) from each of our fronts:", "", "**the paper**", ""]
    out += _table(head, [row(r.rank, r.eta_J, r.eta_M, r.gamma) for r in paper.TABLE2])
    for name, r in doc["runs"].items():
        picks = r.get("selected") or []
        if picks:
            out += [f"**{name}** ({r['archive_size']} designs)", ""]
            out += _table(head, [row(p["rank"], p["eta_J"], p["eta_M"], p["gamma"])
                                 for p in picks])
    return out


def _figures(doc: Doc, combos: Sequence[str]) -> list[str]:
    out = ["## Figures", ""]
    for name, files in doc["figures"].items():
        pngs = [f for f in files if f.endswith(".png")]
        if not pngs:
            continue
        out += [f"### {name}", ""]
        out += [f"![{f.rsplit('/', 1)[-1]}]({f})" for f in pngs]
        out.append("")
    return out
