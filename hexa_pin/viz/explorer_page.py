"""The design explorer's page: plotly figures, meshcat's viewer and the page script, in HTML.

`page_html` fills `hexa_pin/data/explorer.html` with the front's scatter and the plane maps
(plotly figures built here, drawn by plotly.js), the data (`hexa_pin.viz.explorer`) and the
script `hexa_pin/data/explorer.js` that links them to meshcat's viewer. The static page
inlines plotly.js and meshcat's viewer, so it opens with no network; the live page loads them
from its server.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

from hexa_pin.io.resources import DATA_DIR

if TYPE_CHECKING:
    from hexa_pin.viz.explorer import ExplorerRun

#: Marker colours: the front as the figures draw it, the paper's points, the chosen design
#: and the slider's design.
FRONT_COLOUR, PAPER_COLOUR = "#1f77b4", "#d62728"
SELECTED_COLOUR, LIVE_COLOUR = "#ff7f0e", "#2ca02c"


def _gamma_hover(names: list[str], units: list[str], first: int) -> str:
    fmt = [".2f" if u == "deg" else ".4f" for u in units]
    return "<br>".join(
        f"{n} %{{customdata[{first + k}]:{f}}} {u}"
        for k, (n, u, f) in enumerate(zip(names, units, fmt, strict=True))
    )


def front_figure(front: dict[str, Any]) -> dict[str, Any]:
    """The front in its objectives as a plotly figure (dict): one point per design, hover
    with γ and the scores; the paper's Table 2 as a second series when it applies; the
    chosen and the slider's design as one-point series the page moves."""
    import plotly.graph_objects as go

    pts = front["points"]
    names = front["objectives"][:2]
    hover = (f"rank %{{customdata[0]}}<br>{names[0]} %{{x:.4g}}<br>{names[1]} %{{y:.4g}}<br>"
             + _gamma_hover(front["gamma_names"], front["gamma_units"], 1) + "<extra></extra>")
    fig = go.Figure()
    fig.add_scatter(x=[p["xy"][0] for p in pts], y=[p["xy"][1] for p in pts], mode="markers",
                    name=f"front ({len(pts)} designs)", meta="front",
                    customdata=[[p["rank"], *p["gamma"]] for p in pts], hovertemplate=hover,
                    marker={"size": 9, "color": FRONT_COLOUR})
    if front["paper_table2"]:
        rows = front["paper_table2"]
        fig.add_scatter(x=[r["eta_J"] for r in rows], y=[r["eta_M"] for r in rows],
                        mode="markers", name="the paper's Table 2", meta="paper",
                        customdata=[[r["rank"], *r["gamma"]] for r in rows],
                        hovertemplate=hover.replace("rank", "paper's #"),
                        marker={"size": 9, "symbol": "x", "color": PAPER_COLOUR})
    fig.add_scatter(x=[], y=[], mode="markers", name="chosen design", meta="selected",
                    hoverinfo="skip",
                    marker={"size": 17, "color": "rgba(0,0,0,0)",
                            "line": {"width": 2.5, "color": SELECTED_COLOUR}})
    fig.add_scatter(x=[], y=[], mode="markers", name="slider design", meta="live",
                    hovertemplate=f"slider design<br>{names[0]} %{{x:.4g}}<br>{names[1]} "
                    "%{y:.4g}<extra></extra>",
                    marker={"size": 12, "symbol": "diamond", "color": LIVE_COLOUR})
    fig.update_layout(
        xaxis_title=front["axis_titles"][0], yaxis_title=front["axis_titles"][1],
        margin={"l": 60, "r": 10, "t": 10, "b": 90}, hovermode="closest",
        legend={"orientation": "h", "y": -0.22}, clickmode="event", template="plotly_white",
    )
    return json.loads(fig.to_json())


def maps_figure(maps: dict[str, Any] | None) -> dict[str, Any]:
    """1/k_J and 1/k_M on the three planes (two rows of three heatmaps), from a design's
    `maps` (or empty, to be filled by the page)."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    zs = maps["z"] if maps else [0.0, 0.0, 0.0]
    fig = make_subplots(rows=2, cols=3, horizontal_spacing=0.04, vertical_spacing=0.12,
                        subplot_titles=[f"{name} at z = {z:.3f} m" for name in ("1/k_J", "1/k_M")
                                        for z in zs])
    for row, (key, axis) in enumerate((("inv_kJ", "coloraxis"), ("inv_kM", "coloraxis2")),
                                      start=1):
        for col in range(3):
            z = maps[key][col] if maps else [[0.0]]
            fig.add_trace(go.Heatmap(z=z, x=maps["x"] if maps else None,
                                     y=maps["y"] if maps else None, coloraxis=axis,
                                     hovertemplate=f"x %{{x:.3f}} m<br>y %{{y:.3f}} m<br>"
                                     f"{key.replace('inv_', '1/')} %{{z:.4f}}<extra></extra>"),
                          row=row, col=col + 1)
    fig.update_layout(
        coloraxis={"colorscale": "Viridis", "colorbar": {"title": "1/k_J", "len": 0.42,
                                                          "y": 0.78}},
        coloraxis2={"colorscale": "Viridis", "colorbar": {"title": "1/k_M", "len": 0.42,
                                                           "y": 0.22}},
        margin={"l": 50, "r": 10, "t": 40, "b": 30}, height=520, template="plotly_white",
    )
    fig.update_xaxes(title_text="x [m]", row=2)
    fig.update_yaxes(title_text="y [m]", col=1)
    return json.loads(fig.to_json())


def run_scene(run: ExplorerRun) -> list[str]:
    """The run's one meshcat scene (unit links, its workspace box), the camera framed on its
    first design (or the paper's design 60 for an empty front)."""
    from hexa_pin.families.hexa import paper
    from hexa_pin.viz.meshcat_scene import scene_commands

    design = run.ranked(1) if run.front is not None else run.design(paper.map_design().gamma)
    return scene_commands(design, *run.box)


def _script(src: str | None, inline: str | None) -> str:
    if inline is not None:
        return "<script>" + inline.replace("</script", "<\\/script") + "</script>"
    return f'<script src="{src}"></script>'


def page_html(data: dict[str, Any], *, inline_assets: bool) -> str:
    """The explorer page. `data`: {"mode": "live" | "static", "front": front_data(...),
    "panels": {rank: design_panel(...)} (static), "token": ... (live), "first": rank,
    "scene": run_scene(...)}.

    With `inline_assets`, plotly.js and meshcat's viewer are written into the page (the
    static, offline page); otherwise it loads them from `assets/` of its server.
    """
    from plotly.offline import get_plotlyjs

    from hexa_pin.viz.meshcat_scene import viewer_js

    first = (data.get("panels") or {}).get(str(data.get("first")))
    full = dict(data)
    full["front_figure"] = front_figure(data["front"])
    full["maps_figure"] = maps_figure(first["maps"] if first else None)
    payload = json.dumps(full, separators=(",", ":"), allow_nan=False).replace("</", "<\\/")
    template = (DATA_DIR / "explorer.html").read_text(encoding="utf-8")
    app = (DATA_DIR / "explorer.js").read_text(encoding="utf-8")
    run = data["front"]["run"]
    parts = {
        "@TITLE@": f"hexa-pin explore: {Path(run).name or run}",
        "@PLOTLY@": _script("assets/plotly.js", get_plotlyjs() if inline_assets else None),
        "@MESHCAT@": _script("assets/meshcat.js", viewer_js() if inline_assets else None),
        "@DATA@": payload,
        "@APP@": _script(None, app),
    }
    for key, value in parts.items():
        template = template.replace(key, value, 1)
    return template
