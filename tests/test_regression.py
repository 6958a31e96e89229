"""The engine's regression set (benchmarks/regression.py) against its recording.

The recording (tests/data/engine_regression.json) was made with the DOP853 engine of issue 15
(re-recorded from the Dormand-Prince 5(4) engine of "Models as data": every case that moved was
checked against the SciPy reference at rtol 1e-10 and is closer to it but for 8 stiff-structure
cases within 2.4e-6; see the closing note of issue 15), and re-recorded again for the
step-size controller's error floor (session 5 of issue 15: 21 cases moved by more than 1e-8
relative, at most 6e-7; against the reference at rtol 1e-10 the largest error fell from 2.4e-6 to
1.9e-6 and the median of those 21 from 1.6e-7 to 1.1e-7; no count changed), and once more for the
closed-form finish in full contact (its step counts and energy residuals: theta_max, the times and
the counts did not move). A
change of the engine that moves theta_max or a time by more than 1e-6 relative, or any event
count, fails here; re-record deliberately (``python benchmarks/regression.py --record``) and
say why in the change.
"""

import json
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
import regression  # noqa: E402

RECORDING = ROOT / "tests" / "data" / "engine_regression.json"


@pytest.fixture(scope="module")
def current():
    return {**regression.run_simulations(), **regression.run_sweeps()}


def test_regression_set_is_unchanged(current, capsys):
    recorded = json.loads(RECORDING.read_text())
    failed = regression.compare(recorded, current, rtol=1e-6)
    report = capsys.readouterr().out
    assert not failed, report
    assert "0 count differences" in report, report
