"""A run on a JSON input loads no workbook, unit-parsing or PDF library it does not need."""

from __future__ import annotations

import json
import subprocess
import sys

from loadcheck.testing import example_crane_path

PROBE = """
import contextlib, io, sys
from loadcheck.cli import main
with contextlib.redirect_stdout(io.StringIO()):
    code = main(["run", sys.argv[1], "--method", "iso8686-3:2018", "--quiet"])
heavy = ("openpyxl", "reportlab", "pint", "scipy", "tqdm")
print({"code": code, "loaded": sorted(m for m in heavy if m in sys.modules)})
"""


def test_a_json_run_imports_no_workbook_or_pdf_code():
    done = subprocess.run([sys.executable, "-c", PROBE, str(example_crane_path())],
                          capture_output=True, text=True, check=True)
    found = json.loads(done.stdout.strip().splitlines()[-1].replace("'", '"'))
    assert found["code"] in (0, 1)
    assert found["loaded"] == []
