"""The drive-tuning PDF (`loadcheck.report.tuning`): what an engineer reads in it."""

from __future__ import annotations

import io
import json
from datetime import UTC, datetime
from pathlib import Path

import pytest
from pypdf import PdfReader

from loadcheck import tuning
from loadcheck.cli import main
from loadcheck.crane import CraneDefinition
from loadcheck.descriptors import LoadedInput
from loadcheck.plugin_manager import load_plugins
from loadcheck.report.tuning import tuning_pdf_bytes

EXAMPLE_JSON = Path(__file__).resolve().parents[3] / "templates" / "example-crane.json"
TARGET = 2.4


def _data() -> dict:
    data = json.loads(EXAMPLE_JSON.read_text(encoding="utf-8"))
    del data["working_range"]  # two explicit configurations: the test is about the PDF
    data["configurations"] = [data["configurations"][i] for i in (0, 4)]
    data["drives"] = [data["drives"][i] for i in (4, 2)]  # one feasible, one not
    data["analysis"] = {"damping_ratio": 0.05, "coast_times_s": [0.0, 5.0, 10.0]}
    return data


@pytest.fixture(scope="module")
def result() -> tuning.Tuning:
    loaded = LoadedInput(crane=CraneDefinition.model_validate(_data()),
                         file_name="crane.json", sha256="ab" * 32, reader="json")
    return tuning.tune(loaded, load_plugins(), target=TARGET,
                       created=datetime(2026, 1, 2, 3, 4, tzinfo=UTC))


def _text(data: bytes) -> tuple[int, str]:
    reader = PdfReader(io.BytesIO(data))
    return len(reader.pages), "\n".join(p.extract_text() for p in reader.pages)


def test_the_pdf_states_the_settings_and_the_check(result):
    feasible, infeasible = result.drives
    assert feasible.feasible and not infeasible.feasible and infeasible.needed is not None
    data, pages = tuning_pdf_bytes(result)
    count, text = _text(data)
    assert count == pages
    flat = " ".join(text.split())
    assert f'profile = "jerk_limited", jerk_time_s = {feasible.jerk_time_s:g}' in flat
    needed = infeasible.needed
    assert f"at t_a = {needed.acceleration_time_s:g} s" in flat
    assert ("rigid-body loads of the drive as stated (basis "
            f"{result.static_basis})") in flat
    assert "Check passed" in flat
    assert f"page 1 of {pages}" in flat
    for drive in result.drives:
        assert f"Tuning curve, {drive.drive.name}" in flat
    assert f"target = {TARGET:g}" in flat  # the target line in the figure's legend
    first, last = feasible.feasible_jerk_times_s[0]
    assert f"feasible t_j {first:g}…{last:g} s" in flat  # the shaded interval


def test_the_curve_table_lists_every_grid_jerk_time(result):
    _, text = _text(tuning_pdf_bytes(result)[0])
    drive = result.drives[0]
    for point in drive.curve:
        assert f"{point.jerk_time_s:.2f}" in text


def test_the_same_tuning_gives_the_same_bytes(result):
    assert tuning_pdf_bytes(result)[0] == tuning_pdf_bytes(result)[0]


def test_tune_writes_the_pdf(tmp_path, write_json, capsys):
    path = write_json(_data())
    out = tmp_path / "tuning.pdf"
    assert main(["tune", str(path), "--pdf", str(out), "--target", str(TARGET)]) == 1
    assert f"wrote {out}" in capsys.readouterr().out
    pages, text = _text(out.read_bytes())
    assert pages >= 2 and "Settings to enter" in text
    assert not list(tmp_path.glob(".tuning.pdf.*"))  # no temporary file left behind


def test_the_pdf_names_the_monotonicity_assumption_where_the_answer_rests_on_it():
    """With the bisection alone (``--acceleration-search monotone``) the settings to enter
    and the notes say that the shortest t_a rests on monotone feasibility."""
    loaded = LoadedInput(crane=CraneDefinition.model_validate(_data()),
                         file_name="crane.json", sha256="ab" * 32, reader="json")
    assumed = tuning.tune(loaded, load_plugins(), target=TARGET, check=False,
                          acceleration_search="bisection", prove_minimality=False,
                          created=datetime(2026, 1, 2, 3, 4, tzinfo=UTC))
    (searched,) = [d for d in assumed.drives if d.acceleration_search is not None]
    _, text = _text(tuning_pdf_bytes(assumed)[0])
    flat = " ".join(text.split())
    if searched.acceleration_search.minimality == "assumed":
        assert "shortest only on the ASSUMPTION that feasibility is monotone in t_a" in flat
        assert "ASSUMPTION that feasibility is monotone in t_a" in " ".join(assumed.notes)
    else:  # every shorter t_a was judged: nothing rests on the assumption
        assert "ASSUMPTION" not in flat
    assert "galloping" in flat


def test_the_pdf_marks_the_lower_bounds_of_a_bounded_curve(result):
    """The default (bounded) curve: every point that is a lower bound reads '≥ value' in
    the curve table, the figure has the exact points and the bounds as two series, and
    the title block and the notes say which curve was computed; with ``exact_curve`` no
    '≥' and one line."""
    bounded = [p for d in result.drives for p in d.curve if not p.exact]
    assert result.curve == "bounded" and bounded
    _, text = _text(tuning_pdf_bytes(result)[0])
    flat = " ".join(text.split())
    for point in bounded:
        assert f"{point.jerk_time_s:.2f} ≥ {point.governing_factor:.3f}" in flat
    assert "lower bound (≥): the exact value is at least this" in flat  # the legend
    assert "Filled: computed exactly" in flat
    assert "elsewhere a lower bound (≥) that proves the t_j neither" in flat  # title block
    loaded = LoadedInput(crane=CraneDefinition.model_validate(_data()),
                         file_name="crane.json", sha256="ab" * 32, reader="json")
    exact = tuning.tune(loaded, load_plugins(), target=TARGET, exact_curve=True,
                        created=datetime(2026, 1, 2, 3, 4, tzinfo=UTC))
    _, text = _text(tuning_pdf_bytes(exact)[0])
    flat = " ".join(text.split())
    assert "≥" not in flat.replace("≥; --exact-curve", "")
    assert "largest governing factor over the range" in flat
    assert "exact at every t_j (--exact-curve)" in flat
