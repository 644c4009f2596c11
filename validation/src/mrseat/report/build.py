"""The whole report: its sections in order, the files it writes, the command line."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from .ceiling import ceiling_section
from .damper import damper_section
from .document import Doc
from .engines import crosscheck_section
from .honesty import honesty_section
from .inputs import Inputs
from .names import FIGURES_DIR, REPORT_HTML, REPORT_MD
from .optimum import optimum_section
from .paper_figures import figures_section
from .robustness import robustness_section
from .runs import runs_section
from .ssp import ssp_section
from .table2 import table2_section
from .table4 import table4_section

SECTIONS = (
    table4_section,
    table2_section,
    honesty_section,
    optimum_section,
    ceiling_section,
    robustness_section,
    damper_section,
    figures_section,
    ssp_section,
    crosscheck_section,
    runs_section,
)


def build(inp: Inputs) -> Doc:
    """The whole report as a `Doc` (figures written on the way)."""
    doc = Doc("mr-seat-fmu validation report")
    doc.para(
        f"Inputs: models `{inp.models}`, damper validation `{inp.damper}`, sweep "
        f"`{inp.sweep_dir}`, robustness sweep `{inp.robustness_dir}`. Method: the paper (docs/equations.md); its numbers shown beside ours "
        "are `mrseat.report.paper.PAPER`, every other number is computed from the inputs."
    )
    for section in SECTIONS:
        section(doc, inp)
    if doc.missing:
        notice = Doc(doc.title)
        notice.para(
            f"**This report is incomplete:** {len(doc.missing)} part(s) lack an input "
            "(each says which where it would be):"
        )
        notice.items(dict.fromkeys(doc.missing))
        doc.blocks[1:1] = notice.blocks  # under the inputs paragraph
    return doc


def write_report(
    models: str | Path,
    damper: str | Path,
    sweep: str | Path,
    out: str | Path,
    robustness: str | Path | None = None,
    noisy_models: Sequence[str | Path] = (),
    ssp: str | Path = "validation/out/ssp",
    optimum: str | Path | None = None,
    paper_scale: str | Path | None = None,
    crosscheck: str | Path | None = None,
    ceiling: str | Path | None = None,
) -> tuple[Path, Path]:
    """Build the report and write ``report.md`` and ``report.html`` (and the figures)
    into ``out``; returns the two paths. ``robustness``: the robustness sweep's output;
    ``ssp``: `python -m mrseat.ssp_engines`' output; ``optimum``: `python -m
    mrseat.optimum.matrix`' output; ``paper_scale``: `python -m mrseat.table2_cluster`'
    output at the paper's protocol; ``crosscheck``: `python -m mrseat.crosscheck`' output;
    ``ceiling``: `python -m mrseat.optimum.ceiling_matrix`' output."""
    inp = Inputs(
        Path(models),
        Path(damper),
        Path(sweep),
        Path(out),
        None if robustness is None else Path(robustness),
        tuple(Path(d) for d in noisy_models),
        Path(ssp),
        None if optimum is None else Path(optimum),
        None if paper_scale is None else Path(paper_scale),
        None if crosscheck is None else Path(crosscheck),
        None if ceiling is None else Path(ceiling),
    )
    md, page, _ = _write(inp)
    return md, page


def _write(inp: Inputs) -> tuple[Path, Path, list[str]]:
    """The report written into ``inp.out``: its two paths and its missing parts."""
    inp.out.mkdir(parents=True, exist_ok=True)
    doc = build(inp)
    md, page = inp.out / REPORT_MD, inp.out / REPORT_HTML
    md.write_text(doc.markdown(), encoding="utf-8")
    page.write_text(doc.html(), encoding="utf-8")
    return md, page, list(dict.fromkeys(doc.missing))


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m mrseat.report", description=__doc__.split("\n\n")[0]
    )
    parser.add_argument("--models", default="models", help="train's output")
    parser.add_argument(
        "--damper", default="validation/out/damper", help="damper validation output"
    )
    parser.add_argument(
        "--sweep", default="validation/out/sweep", help="scenario sweep output"
    )
    parser.add_argument(
        "--robustness",
        metavar="DIR",
        help="robustness sweep output (`python -m mrseat.sweep --robustness`)",
    )
    parser.add_argument(
        "--noisy-models",
        metavar="DIR",
        action="append",
        default=[],
        help="train --force-noise output, for Table 2's noise rows (repeatable)",
    )
    parser.add_argument("--out", default="validation/out", help="output directory")
    parser.add_argument(
        "--ssp",
        default="validation/out/ssp",
        help="python -m mrseat.ssp_engines output",
    )
    parser.add_argument(
        "--optimum",
        metavar="DIR",
        help="semi-active optimum output (`python -m mrseat.optimum.matrix`)",
    )
    parser.add_argument(
        "--paper-scale",
        metavar="DIR",
        help="Table 2 at the paper's protocol (`python -m mrseat.table2_cluster`)",
    )
    parser.add_argument(
        "--crosscheck",
        metavar="DIR",
        help="importer cross-check output (`python -m mrseat.crosscheck`)",
    )
    parser.add_argument(
        "--ceiling",
        metavar="DIR",
        help="causal ceiling output (`python -m mrseat.optimum.ceiling_matrix`)",
    )
    args = parser.parse_args(argv)
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        parser.error(f"--out {out} exists and is not a directory")
    inp = Inputs(
        Path(args.models),
        Path(args.damper),
        Path(args.sweep),
        out,
        None if args.robustness is None else Path(args.robustness),
        tuple(Path(d) for d in args.noisy_models),
        Path(args.ssp),
        None if args.optimum is None else Path(args.optimum),
        None if args.paper_scale is None else Path(args.paper_scale),
        None if args.crosscheck is None else Path(args.crosscheck),
        None if args.ceiling is None else Path(args.ceiling),
    )
    try:
        md, page, missing = _write(inp)
    except OSError as e:
        print(f"error: cannot write the report into {out}: {e}", file=sys.stderr)
        return 2
    print(f"report: {md}, {page} (figures in {out / FIGURES_DIR})")
    if missing:
        print(
            f"the report is incomplete: {len(missing)} part(s) lack an input:",
            file=sys.stderr,
        )
        for m in missing:
            print(f"  - {m}", file=sys.stderr)
        return 1
    return 0
