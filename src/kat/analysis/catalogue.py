"""Every table, the claims report and their file names: what ``kat analyse`` and the workflow write."""

from __future__ import annotations

from pathlib import Path

from kat.analysis import claims as claims_module
from kat.analysis.data import StudyData
from kat.analysis.labels import THESIS_TASKS, task_table_id
from kat.analysis.table import Table, write_table, write_text
from kat.analysis.tables_appendix import appendix_tables
from kat.analysis.tables_chapters import CHAPTER_TABLES
from kat.analysis.thesis import load_thesis_tables, thesis_table


def build_tables(data: StudyData) -> list[Table]:
    """Tables A.1, 4.5-4.9, 5.5, 5.6, B.1-B.20, C.1-C.5, D.1-D.12 (per-task ones for the tasks present)."""
    return [build(data) for build in CHAPTER_TABLES.values()] + appendix_tables(data)


def table_ids(tasks) -> list[str]:
    """The ids :func:`build_tables` produces for a study of these target tasks (known before any run)."""
    tasks = sorted(
        tasks, key=lambda t: (THESIS_TASKS.index(t) if t in THESIS_TASKS else len(THESIS_TASKS), t)
    )
    per_task = [("B", 1), ("B", 6), ("B", 11), ("B", 16), ("C", 1)]
    ids = list(CHAPTER_TABLES)
    for prefix, first in per_task:
        ids += [task_table_id(prefix, first, t) for t in tasks]
    ids.append("D.1")
    ids += [task_table_id("D", 2, t) for t in tasks]
    ids += [task_table_id("D", 7, t) for t in tasks]
    ids.append("D.12")
    return ids


def _stem(table_id: str) -> str:
    return "table_" + table_id.replace(".", "_")


def published(table_id: str) -> bool:
    return table_id in load_thesis_tables()["tables"]


def table_files(tasks) -> list[str]:
    """File names (relative to the tables directory) written for a study of these target tasks."""
    names = []
    for table_id in table_ids(tasks):
        names += [f"{_stem(table_id)}.csv", f"{_stem(table_id)}.md"]
        if published(table_id):
            names += [f"{_stem(table_id)}_vs_thesis.csv", f"{_stem(table_id)}_vs_thesis.md"]
    return names + ["index.md"]


def write_tables(data: StudyData, out_dir: str | Path) -> list[Path]:
    """Write every table (and its side-by-side with the thesis where published) plus an index."""
    out = Path(out_dir)
    written, index = [], ["# Tables", "", "| table | title | vs thesis |", "|---|---|---|"]
    for table in build_tables(data):
        thesis = thesis_table(table.id) if published(table.id) else None
        written += write_table(table, out, thesis)
        link = f"[{table.id}]({table.stem}.md)"
        versus = f"[side by side]({table.stem}_vs_thesis.md)" if thesis is not None else "not published"
        index.append(f"| {link} | {table.title} | {versus} |")
    written.append(write_text(out / "index.md", "\n".join(index) + "\n"))
    return written


def write_claims(
    data: StudyData, markdown_path: str | Path, csv_path: str | Path | None = None, context: str = ""
) -> list[Path]:
    return claims_module.write_claims(claims_module.evaluate_claims(data), markdown_path, csv_path, context)
