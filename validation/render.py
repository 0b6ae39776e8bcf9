"""Render each validation page's table of figures from the figures its tests recorded.

    python validation/render.py           # rewrite the tables in validation/<case>/README.md
    python validation/render.py --check   # exit 1 naming the pages whose table is stale

A page holds its table between the lines `<!-- figures -->` and `<!-- /figures -->`; everything
else on the page is prose. The figures come from `validation/<case>/figures.json`, written by the
tests (`pytest --update-figures`, tests/figures.py), never by hand.
"""

import argparse
import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
BEGIN, END = "<!-- figures -->", "<!-- /figures -->"


def _number(x: float) -> str:
    return f"{x:.4g}" if abs(x) >= 1e-3 or x == 0 else f"{x:.3e}"


def table(figures: dict) -> str:
    """The markdown table of one case's figures, in the order of their names."""
    rows = ["| figure | measured | moves by at most | gate | test |", "|---|---|---|---|---|"]
    for name in sorted(figures):
        f = figures[name]
        unit = f" {f['unit']}" if f.get("unit") else ""
        cells = [f["what"], f"{_number(f['value'])}{unit}", _number(f["tol"]), f.get("gate") or "-", f"`{f['test']}`"]
        rows.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
    return "\n".join(rows)


def rendered(page: Path) -> str:
    """The page's text with its table made from its figures.json."""
    text = page.read_text(encoding="utf-8")
    if BEGIN not in text or END not in text:
        raise SystemExit(f"{page}: no {BEGIN} ... {END} block for the table")
    data = page.with_name("figures.json")
    figures = json.loads(data.read_text(encoding="utf-8")) if data.is_file() else {}
    body = table(figures) if figures else "(no figures recorded yet: run the tests named above with --update-figures)"
    head, rest = text.split(BEGIN, 1)
    return f"{head}{BEGIN}\n{body}\n{END}{rest.split(END, 1)[1]}"


def pages():
    return sorted(HERE.glob("*/README.md"))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="only report stale pages")
    args = ap.parse_args(argv)
    stale = [p for p in pages() if rendered(p) != p.read_text(encoding="utf-8")]
    if args.check:
        for p in stale:
            print(f"{p.relative_to(HERE.parent)}: its table differs from figures.json (run python validation/render.py)")
        return 1 if stale else 0
    for p in stale:
        p.write_text(rendered(p), encoding="utf-8")
        print(f"rendered {p.relative_to(HERE.parent)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
