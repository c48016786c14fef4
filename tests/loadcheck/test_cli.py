"""The command line: exit codes, messages, outputs."""

from __future__ import annotations

import json
import os

import pytest

from loadcheck import __version__
from loadcheck.cli import main
from loadcheck.results import LoadSummary


def test_version(capsys):
    with pytest.raises(SystemExit) as info:
        main(["--version"])
    assert info.value.code == 0
    assert capsys.readouterr().out.strip() == f"loadcheck {__version__}"


@pytest.mark.parametrize("command", ["run", "demo", "validate", "template", "plugins", "schema"])
def test_help_on_each_command(command, capsys):
    with pytest.raises(SystemExit) as info:
        main([command, "--help"])
    assert info.value.code == 0
    assert "exit codes" in capsys.readouterr().out


def test_schema_is_the_crane_definition_schema(capsys):
    assert main(["schema"]) == 0
    schema = json.loads(capsys.readouterr().out)
    assert schema["title"] == "CraneDefinition"
    assert "configurations" in schema["required"]


def test_bad_input_lists_every_problem_with_its_json_path(example_data, write_json, capsys):
    example_data["masses"]["items"][0]["masss_kg"] = 100.0  # typo'd field
    example_data["masses"]["items"][1]["mass_kg"] = -9000.0  # negative mass
    example_data["configurations"][2]["omega2_rad_s"] = 1.0  # below √(g/5 m) = 1.4007
    path = write_json(example_data)
    before = (path.read_bytes(), path.stat().st_mtime_ns)
    assert main(["run", str(path), "--json", str(path.with_suffix(".out.json"))]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert "masses.items[0].masss_kg: unknown field 'masss_kg' (did you mean 'mass_kg'?)" in err
    assert "masses.items[1].mass_kg: must be greater than 0 (found -9000.0)" in err
    assert "configurations[2].omega2_rad_s: ω2 = 1 rad/s must be above" in err
    assert "3 problems found" in err
    assert not path.with_suffix(".out.json").exists()
    assert (path.read_bytes(), path.stat().st_mtime_ns) == before  # input never written


def test_invalid_json_is_located(tmp_path, capsys):
    path = tmp_path / "broken.json"
    path.write_text('{"crane": {"manufacturer": "A",\n}', encoding="utf-8")
    assert main(["run", str(path)]) == 2
    assert "broken.json" in (err := capsys.readouterr().err) and "line 2, column 1" in err


def test_unknown_suffix_and_missing_file(tmp_path, capsys):
    assert main(["run", str(tmp_path / "nothing.json")]) == 2
    assert "file not found" in capsys.readouterr().err
    other = tmp_path / "crane.txt"
    other.write_text("x", encoding="utf-8")
    assert main(["run", str(other)]) == 2
    assert "no reader takes .txt files" in capsys.readouterr().err


def test_run_writes_the_summary_and_exit_code_follows_verdicts(two_mass_data, write_json,
                                                               tmp_path):
    out = tmp_path / "out" / "summary.json"
    path = write_json(two_mass_data)
    assert main(["run", str(path), "--method", "iso8686-3:2018", "--json", str(out)]) == 0
    summary = LoadSummary.model_validate_json(out.read_text(encoding="utf-8"))
    assert [r.method for r in summary.results] == ["iso8686-3:2018"]
    two_mass_data["design"]["phi5_assumed"] = 1.2
    path = write_json(two_mass_data, "low.json")
    assert main(["run", str(path), "--method", "iso8686-3:2018", "--json", str(out)]) == 1
    summary = LoadSummary.model_validate_json(out.read_text(encoding="utf-8"))
    (verdict, *_) = summary.results[0].verdicts
    assert verdict.check == "phi5_assumed ≥ phi5_inertia" and verdict.status == ["fail"]
    assert [p for p in os.listdir(out.parent) if p.endswith(".tmp")] == []


def test_case_error_exit_code(two_mass_data, write_json, capsys):
    for item in two_mass_data["masses"]["items"]:  # no inertia: FEM 1.001's m2 would be 0
        item["radius_m"] = 0.0
    two_mass_data["masses"]["drive_inertia_kg_m2"] = 0.0
    path = write_json(two_mass_data)
    assert main(["run", str(path), "--method", "fem1001:1998",
                 "--method", "iso8686-3:2018"]) == 4
    out = capsys.readouterr().out
    assert "1 cases errored" in out and "not applicable" not in out


def test_a_method_that_does_not_apply_is_no_case_error(two_mass_data, write_json, capsys):
    two_mass_data["design"]["phi5_assumed"] = 2.4  # outside ISO 8686-1's 1…2: cannot apply
    path = write_json(two_mass_data)
    assert main(["run", str(path), "--method", "iso8686-1:2012",
                 "--method", "iso8686-3:2018"]) == 0
    out = capsys.readouterr().out
    assert "1 cases not applicable" in out and "errored" not in out


def test_unknown_method_is_a_usage_error(two_mass_data, write_json, capsys):
    assert main(["run", str(write_json(two_mass_data)), "--method", "nope:1"]) == 2
    assert "unknown method id 'nope:1'" in capsys.readouterr().err


def test_unwritable_output_exit_code(two_mass_data, write_json, tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("", encoding="utf-8")
    path = write_json(two_mass_data)
    assert main(["run", str(path), "--json", str(blocker / "summary.json")]) == 5
    assert "cannot be written" in capsys.readouterr().err


def test_demo_leaves_the_example_results_on_disk(tmp_path, capsys):
    out = tmp_path / "demo"
    assert main(["demo", "--out", str(out)]) == 0
    (result,) = [p for p in out.iterdir() if p.suffix == ".json"]
    summary = LoadSummary.model_validate_json(result.read_text(encoding="utf-8"))
    assert summary.crane.crane.model == "TC 12/75 example"
    assert {"iso8686-1:2012", "iso8686-3:2018"} <= {m.id for m in summary.methods}
    assert "results written to" in capsys.readouterr().out


def test_plugins_lists_id_standard_edition_plugin_version(capsys):
    assert main(["plugins"]) == 0
    out = capsys.readouterr().out
    row = [line.split() for line in out.splitlines() if line.startswith("iso8686-3:2018")][0]
    assert row[:6] == ["iso8686-3:2018", "ISO", "8686-3", "2018", "rigid_body", "loadcheck"]
    assert row[6] == __version__


def test_standards_dir_does_not_outlive_the_command(tmp_path, capsys):
    from loadcheck import standards_data

    folder = tmp_path / "editions"
    folder.mkdir()
    assert main(["plugins", "--standards-dir", str(folder)]) == 0
    assert folder not in standards_data.search_dirs()


def test_outputs_never_overwrite_the_input(two_mass_data, write_json, tmp_path, capsys):
    path = write_json(two_mass_data)
    before = path.read_bytes()
    assert main(["run", str(path), "--json", str(path)]) == 2
    assert "would overwrite" in capsys.readouterr().err
    same = tmp_path / "out"
    assert main(["run", str(path), "--json", str(same), "--pdf", str(same)]) == 2
    assert main(["template", str(path), "--from", str(path)]) == 2
    assert main(["template", str(tmp_path / "t.json")]) == 2
    assert "written as .xlsx" in capsys.readouterr().err
    assert path.read_bytes() == before and not same.exists()


def test_validate_checks_method_options(two_mass_data, write_json, capsys):
    two_mass_data["method_options"] = {"iso8686-1:2021": {"phi5": 1.6}}
    assert main(["validate", str(write_json(two_mass_data))]) == 2
    assert "no method 'iso8686-1:2021' is registered" in capsys.readouterr().err


@pytest.mark.parametrize("text", ['{"a": ' + "1" * 5000 + "}", "[" * 100000])
def test_pathological_json_is_bad_input_not_a_crash(tmp_path, capsys, text):
    path = tmp_path / "odd.json"
    path.write_text(text, encoding="utf-8")
    assert main(["run", str(path)]) == 2
    assert "Traceback" not in capsys.readouterr().err


def test_layout_with_json_is_refused(two_mass_data, write_json, tmp_path, capsys):
    layout = tmp_path / "l.toml"
    layout.write_text("", encoding="utf-8")
    assert main(["run", str(write_json(two_mass_data)), "--layout", str(layout)]) == 2
    assert "--layout applies to workbooks only" in capsys.readouterr().err


def test_a_bug_is_one_line_with_its_own_exit_code(monkeypatch, capsys):
    from loadcheck import cli

    def broken(args):
        raise AttributeError("oops")

    monkeypatch.setattr(cli, "cmd_schema", broken)
    monkeypatch.delenv("LOADCHECK_DEBUG", raising=False)
    assert main(["schema"]) == 6
    err = capsys.readouterr().err
    assert "internal error (AttributeError: oops)" in err and "Traceback" not in err
