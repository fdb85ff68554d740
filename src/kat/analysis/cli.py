"""``kat analyse``: tables, figures and the claims report from a study's aggregate datasets."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from kat.analysis.data import StudyData


def add_analyse_parser(sub) -> None:
    parser = sub.add_parser(
        "analyse",
        help="rebuild the thesis's tables, figures and claims report from results/aggregate",
        description="Write results/tables (CSV + Markdown + side by side with the thesis), results/figures "
        "(PNG + SVG) and results/report/claims.md from the aggregate datasets.",
    )
    parser.add_argument(
        "aggregate",
        nargs="?",
        default="results/aggregate",
        help="directory holding the aggregate Parquet datasets (default: results/aggregate)",
    )
    parser.add_argument("--out", default="results", help="results root to write into (default: results)")
    parser.add_argument(
        "--table", action="append", metavar="ID", help="only this table (repeatable), e.g. A.1"
    )
    parser.add_argument(
        "--figure", action="append", metavar="ID", help="only this figure (repeatable), e.g. 4.3"
    )
    parser.add_argument("--no-tables", action="store_true", help="skip the tables")
    parser.add_argument("--no-figures", action="store_true", help="skip the figures")
    parser.add_argument("--no-claims", action="store_true", help="skip the claims report")
    parser.add_argument(
        "--synthetic",
        type=int,
        metavar="SEEDS",
        help="analyse a synthetic study with this many runs per cell instead (a preview)",
    )
    parser.set_defaults(func=cmd_analyse)


def cmd_analyse(args: argparse.Namespace) -> int:
    from kat.analysis import catalogue, figures

    if args.synthetic is not None:
        from kat.analysis.synthetic import synthetic_study

        if args.synthetic < 1:
            print("kat analyse: --synthetic needs at least 1 run per cell", file=sys.stderr)
            return 2
        data = synthetic_study(seeds=args.synthetic)
    else:
        try:
            data = StudyData.load(args.aggregate)
        except FileNotFoundError as error:
            print(f"kat analyse: {error}", file=sys.stderr)
            return 2
    out = Path(args.out)
    only = bool(args.table or args.figure)
    written: list[Path] = []
    if args.table or not (only or args.no_tables):
        ids = args.table or catalogue.table_ids(data.tasks)
        known = set(catalogue.table_ids(data.tasks))
        unknown = [i for i in ids if i not in known]
        if unknown:
            print(f"kat analyse: unknown table {unknown}; this study has {sorted(known)}", file=sys.stderr)
            return 2
        for table_id in ids:
            paths = catalogue.write_table_files(data, table_id, out / "tables")
            print(f"table {table_id}: {', '.join(str(p) for p in paths)}", flush=True)
            written += paths
        if not args.table:
            written.append(catalogue.write_index(ids, out / "tables"))
    if args.figure or not (only or args.no_figures):
        ids = args.figure or figures.figure_ids(data)
        unknown = [i for i in ids if i not in figures.FIGURES]
        if unknown:
            print(f"kat analyse: unknown figure {unknown}; figures: {list(figures.FIGURES)}", file=sys.stderr)
            return 2
        for figure_id in ids:
            paths = figures.write_figures(data, out / "figures", ids=[figure_id])
            print(f"figure {figure_id}: {', '.join(str(p) for p in paths) or 'no data to draw'}", flush=True)
            written += paths
    if not (only or args.no_claims):
        paths = catalogue.write_claims(
            data,
            out / "report" / "claims.md",
            out / "report" / "claims.csv",
            context=f"Computed by `kat analyse` from {args.aggregate}.",
        )
        print(f"claims: {', '.join(str(p) for p in paths)}", flush=True)
        written += paths
    print(f"{len(written)} files written under {out}")
    return 0
