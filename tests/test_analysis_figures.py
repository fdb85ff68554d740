"""The thesis figures: every id renders from full and sparse studies, files are reproducible byte for byte,
the SOM is deterministic, and the predicted file list matches what is written."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.colors import to_hex

from kat.analysis import figures, som
from kat.analysis.data import VARIANT_COLOUR
from kat.analysis.synthetic import synthetic_study

FULL = {"seeds": 3, "generations": 6, "population": 8}
# the shape of a tiny real aggregate: one target task, two variants, single seeds
SPARSE = {"seeds": 1, "tasks": ("4v3",), "variants": ("os", "ons"), "generations": 2, "population": 8,
          "blocks": 2}


@pytest.fixture(scope="module")
def full():
    return synthetic_study(**FULL)


@pytest.fixture(scope="module")
def sparse():
    return synthetic_study(**SPARSE)


# one figure of each builder, rewritten to check reproducibility (all of them twice would be slow)
ONE_OF_EACH = ["4.4", "4.6", "4.7", "4.9", "4.10", "5.1", "5.3", "E.1", "E.2"]


@pytest.fixture(scope="module")
def written(full, tmp_path_factory):
    """All the full study's figures, and one of each kind written again into another directory."""
    return (figures.write_figures(full, tmp_path_factory.mktemp("first")),
            figures.write_figures(full, tmp_path_factory.mktemp("second"), ids=ONE_OF_EACH))


def _config(data):
    return data.tasks, data.variants, data.methods, data.algorithms


def test_every_figure_is_written_as_png_and_svg(full, written):
    first, _ = written
    assert sorted(p.name for p in first) == sorted(figures.expected_figure_files(*_config(full)))
    assert figures.figure_ids(full) == list(figures.FIGURES)
    for path in first:
        assert path.is_file() and path.stat().st_size > 1000
    assert not [p for p in first[0].parent.iterdir() if p.name.startswith(".")]  # no temporaries left


def test_reruns_are_byte_identical(written):
    first, second = written
    assert len(second) == 2 * len(ONE_OF_EACH)
    by_name = {p.name: p for p in first}
    for again in second:
        assert again.read_bytes() == by_name[again.name].read_bytes(), again.name


def test_sparse_study_renders_the_figures_it_can(sparse, tmp_path):
    ids = figures.figure_ids(sparse)
    # one task: no SOMs of 5v3..6v5; no GNS/OGN: no E.3
    assert ids == ["4.3", "4.4", "4.5", "4.6", "4.7", "4.8", "4.9", "4.10", "5.1", "5.2", "5.3", "E.1", "E.2"]
    paths = figures.write_figures(sparse, tmp_path)
    assert sorted(p.name for p in paths) == sorted(figures.expected_figure_files(*_config(sparse)))
    assert all(p.stat().st_size > 1000 for p in paths)


@pytest.mark.parametrize("study", ["full", "sparse"])
def test_every_figure_has_a_title_axis_labels_and_a_legend(study, request):
    data = request.getfixturevalue(study)
    for figure_id in figures.figure_ids(data):
        assert figures.builder(figure_id)(data) is not None, figure_id
        fig = figures.draw(figure_id, data)
        assert fig._suptitle is not None and fig._suptitle.get_text().startswith(f"Figure {figure_id}:")
        assert fig.legends, figure_id
        for ax in fig.axes:
            if ax.axison:
                assert ax.get_xlabel() or ax.get_ylabel(), (figure_id, ax.get_title())


def test_progression_lines_use_variant_colours_and_transfer_styles(sparse):
    fig = figures.draw("4.4", sparse)
    lines = {(to_hex(line.get_color()), line.get_linestyle()) for line in fig.axes[0].get_lines()}
    assert lines == {(VARIANT_COLOUR[v], style) for v in ("os", "ons") for style in ("-", "--")}


def test_predicted_files_follow_the_study_config():
    names = figures.expected_figure_files(["4vs3", "6v5"], ["os", "gns"], ["hyperneat"], [])
    ids = {n.rsplit(".", 1)[0] for n in names}
    assert ids == {"figure_4_4", "figure_4_6", "figure_4_7", "figure_4_9", "figure_4_10", "figure_4_14",
                   "figure_E_1", "figure_E_3"}
    assert len(names) == 2 * len(ids) and all(n.endswith((".png", ".svg")) for n in names)


def test_missing_parts_of_a_study_give_no_ids_and_a_titled_note(tmp_path):
    td_only = synthetic_study(seeds=1, tasks=("4v3",), methods=(), blocks=2)
    assert figures.figure_ids(td_only) == ["5.1"]
    assert figures.builder("4.3")(td_only) is None
    note = figures.draw("4.3", td_only)
    assert note._suptitle.get_text().startswith("Figure 4.3:")
    assert [p.name for p in figures.write_figures(td_only, tmp_path, ids=["E.2"])] == \
        ["figure_E_2.png", "figure_E_2.svg"]


def test_a_som_panel_without_enough_genomes_is_annotated_not_trained():
    data = synthetic_study(seeds=1, tasks=("4v3",), variants=("os",), methods=("hyperneat",),
                           algorithms=(), generations=2, population=1)
    fig = figures.draw("4.10", data)
    texts = [t.get_text() for ax in fig.axes for t in ax.texts]
    assert any("one genome" in t for t in texts)


# ---- the SOM ----


def test_som_is_deterministic_and_its_umatrix_has_the_map_shape():
    vectors = np.random.default_rng(1).random((200, 4))
    codebook, umatrix = som.train_som(vectors, seed=3, iterations=300)
    again, umatrix_again = som.train_som(vectors, seed=3, iterations=300)
    rows, cols = som.map_shape(200)
    assert codebook.shape == (rows, cols, 4) and umatrix.shape == (rows, cols)
    assert np.array_equal(codebook, again) and np.array_equal(umatrix, umatrix_again)
    assert np.isclose(umatrix.max(), 1.0) and umatrix.min() >= 0.0
    other, _ = som.train_som(vectors, seed=4, iterations=300)
    assert not np.array_equal(codebook, other)
    assert som.train_som(vectors, rows=4, cols=7, iterations=100)[1].shape == (4, 7)


def test_map_size_grows_with_the_data_within_bounds():
    assert som.map_shape(1) == (3, 3)
    assert som.map_shape(3000) == (12, 12)
    sides = [som.map_shape(n)[0] for n in (10, 100, 1000, 10_000)]
    assert sides == sorted(sides)


@pytest.mark.parametrize("vectors", [np.empty((0, 4)), np.ones((1, 4)), np.full((5, 4), 0.3),
                                     [[0.1, np.nan, 0.2, 0.3], [0.5, 0.5, 0.5, 0.5]]])
def test_degenerate_data_give_an_untrained_map_without_error(vectors):
    assert som.is_degenerate(vectors)
    codebook, umatrix = som.train_som(vectors, rows=3, cols=3)
    assert codebook.shape == (3, 3, 4) and np.all(umatrix == 0.0)
