"""The paper's reported numbers side by side with hexa-pin's: data, comparisons, REPORT.md.

The paper's numbers are `hexa_pin.families.hexa.paper` (nothing computed there); `compare`
evaluates hexa-pin on
the same designs under each layout, working mode and model variant; `markdown` writes the
report. Figures live in `hexa_pin.viz.figures`.
"""
