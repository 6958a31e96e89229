"""Property-based fuzz test of the command line: whatever the arguments, never a traceback.

Hypothesis draws arguments for every subcommand: numbers from the whole float range (inf, nan,
huge, tiny, negative, and text that is no number), files from a set of malformed records, and
output paths that are folders, in missing folders or of the wrong kind. Each example runs the
real CLI in this process (``rocking.cli.main``) and must end with exit status 0, or 2 with a
one-line message, or 1 with a one-line report of a numerical failure; never an exception.

Sizes are kept tiny (grids of 1-3 points, short runs) so that the default profile stays well
under a minute; HYPOTHESIS_PROFILE=thorough runs 500 examples per subcommand.
"""

import hashlib
import os
import re
import signal
import stat
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rocking.cli import main

# text for numbers: the whole float range, the special values, and things that are no number
SPECIAL = [
    "0",
    "-0",
    "nan",
    "-nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "5e-324",
    "1e200",
    "-1e200",
    "1e12",
    "1e-300",
    "True",
    "abc",
    "",
    ",",
    "1,2",
    "0x10",
    "1_0",
]
any_float = st.floats(allow_nan=True, allow_infinity=True).map(repr)
number = st.one_of(st.sampled_from(SPECIAL), any_float, st.floats(-10, 10).map(lambda v: f"{v:.3g}"))
positive = st.one_of(number, st.floats(0.05, 5).map(lambda v: f"{v:.3g}"))
count = st.one_of(st.integers(-3, 3).map(str), st.sampled_from(["0", "1e8", "100000000", "2.5", "x", "-1"]))


def _grid(lo, hi):
    """START:STOP:N with a tiny N mostly, and the odd huge, negative or malformed one."""
    simple = st.tuples(st.floats(lo, hi), st.floats(lo, hi), st.integers(1, 3)).map(
        lambda t: f"{t[0]:.3g}:{t[1]:.3g}:{t[2]}"
    )
    wild = st.tuples(number, number, count).map(":".join)
    return st.one_of(simple, wild, st.sampled_from(["1:2", "a:b:c", "1:2:3:4", "-5:50:10", "1:2:0"]))


# Valid runs that take seconds (long free motion, very stiff or very tight tolerances) are left to
# the tests that mean them; the fuzz test is about bad input.
# (A needle, alpha < 1e-3 rad, impacts thousands of times a second: a map of four took 20 s here.)
_SLOW = {
    "--t-end": (200, 1e5),
    "--omega-n-over-p": (300, 1e9),
    "--omega-n": (300, 1e9),
    "--rtol": (0, 1e-10),
    "--alpha": (0, 1e-3),
}


def _fast_enough(argv):
    for option, (lo, hi) in _SLOW.items():
        for k, arg in enumerate(argv[:-1]):
            if arg == option:
                try:
                    value = abs(float(argv[k + 1]))
                except ValueError:
                    continue
                if lo < value < hi:
                    return False
    return True


REPOSITORY = Path(__file__).resolve().parents[2]
_NOT_SOURCES = {".git", ".venv", "venv", "__pycache__", ".hypothesis", ".pytest_cache", ".mypy_cache", ".ruff_cache"}


def _kind_and_bytes(path):
    """What a path is and holds, to compare before and after the fuzz (a link by its target)."""
    info = os.lstat(path)
    if stat.S_ISLNK(info.st_mode):
        return "link", os.readlink(path)
    if stat.S_ISREG(info.st_mode):
        return "file", hashlib.sha256(path.read_bytes()).hexdigest()
    return stat.S_IFMT(info.st_mode), None


def _tree_state(root):
    """(path, size, mtime) of every file of the repository but the environments and caches."""
    state = {}
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames[:] = [n for n in dirnames if n not in _NOT_SOURCES and not n.endswith(".egg-info")]
        for name in filenames:
            path = Path(dirpath) / name
            info = os.lstat(path)
            state[str(path.relative_to(root))] = (info.st_size, info.st_mtime_ns)
    return state


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """Malformed (and a few good) records and output paths, by name."""
    d = tmp_path_factory.mktemp("fuzz")
    t = np.arange(0, 4, 0.01)
    good = "\n".join(f"{a:.4f} {b:.5f}" for a, b in zip(t, 0.3 * np.sin(3 * t)))
    records = {
        "good.txt": good,
        "empty.txt": "",
        "text.txt": "hello world\n",
        "one_column.txt": "0\n1\n2\n",
        "three_columns.csv": "0,1,2\n0.01,1,2\n",
        "nan.txt": "0 0\n0.01 nan\n0.02 0\n",
        "inf.txt": "0 0\n0.01 inf\n0.02 0\n",
        "nonuniform.txt": "0 0\n0.01 0.1\n0.05 0\n",
        "decreasing.txt": "0 0\n-0.01 0.1\n-0.02 0\n",
        "repeated.txt": "0 0\n0 0.1\n0.01 0\n",
        "huge_dt.txt": "0 0\n1e9 0.1\n2e9 0\n",
        "tiny_dt.txt": "0 0\n1e-300 0.1\n2e-300 0\n",
        "huge_value.txt": "0 0\n0.01 1e300\n0.02 0\n",
        "one_sample.txt": "0 0.1\n",
        "late_start.txt": "\n".join(f"{a + 1e6:.4f} {b:.5f}" for a, b in zip(t, 0.3 * np.sin(3 * t))),
        "bad.AT2": "PEER\nheader\nheader\nNPTS= 1000, DT= .0100 SEC\n0.1 0.2 0.3\n",
        "zero_dt.AT2": "PEER\nheader\nheader\nNPTS= 3, DT= 0 SEC\n0.1 0.2 0.3\n",
        "garbage.AT2": "",
    }
    for name, text in records.items():
        (d / name).write_text(text)
    # a vertical record whose ground falls faster than g at t = 1 s (the run ends there, with a warning)
    (d / "falling.txt").write_text("\n".join(f"{a:.4f} {-1.3 if 1 <= a <= 1.5 else 0.1:.3f}" for a in t))
    (d / "binary.txt").write_bytes(np.random.default_rng(0).bytes(3000))
    (d / "folder").mkdir()
    if hasattr(os, "mkfifo"):
        os.mkfifo(d / "fifo.txt")
    (d / "cache_file").write_text("a file where a folder should be")
    # output targets that are not rocking's: never replaced, whatever the options (checked at the end)
    (d / "users-notes.txt").write_text("the user's notes\n")
    (d / "notes.nc").write_text("the user's notes, named .nc\n")
    (d / "notes.png").write_text("the user's notes, named .png\n")
    (d / "link.nc").symlink_to(d / "users-notes.txt")
    foreign = ["notes.nc", "notes.png", "link.nc"]
    if hasattr(os, "mkfifo"):
        for name in ("pipe.nc", "pipe.png"):
            os.mkfifo(d / name)
            foreign.append(name)
    record_args = [str(d / n) for n in [*records, "binary.txt", "folder", "fifo.txt", "missing.txt"]]
    record_args += ["p695:nearfield_pulse:1:a", "p695:nope:1:a", "p695:farfield:999:a", "p695:", "-", ""]
    return dict(
        dir=d,
        records=record_args,
        nc=[str(d / "out.nc"), str(d), str(d / "missing" / "out.nc"), str(d / "out.txt"), ""]
        + [str(d / n) for n in foreign if n.endswith(".nc")],
        png=[str(d / "fig.png"), str(d), str(d / "missing" / "fig.png"), str(d / "fig"), str(d / "f.xyz")]
        + [str(d / n) for n in foreign if n.endswith(".png")],
        protected={name: _kind_and_bytes(d / name) for name in [*foreign, "users-notes.txt"]},
        repository=_tree_state(REPOSITORY),
        cache=[str(d / "cache"), str(d / "cache_file")],
        falling=str(d / "falling.txt"),
    )


def _g(lo, hi):
    """A good value in [lo, hi], as text."""
    return st.floats(lo, hi).map(lambda v: f"{v:.4g}")


def _options(draw, table, flags=(), required=()):
    """Options of ``table`` (option -> (good strategy, bad strategy)): the ``required`` ones and
    a few more; all with good values, or all but one (half the time), or each either way."""
    chosen = list(required) + draw(
        st.lists(st.sampled_from(sorted(set(table) - set(required))), unique=True, max_size=3)
    )
    mode = draw(st.sampled_from(["good", "one bad", "one bad", "any"]))
    bad = draw(st.sampled_from(chosen)) if chosen and mode == "one bad" else None
    argv = []
    for option in chosen:
        good, wrong = table[option]
        value = st.one_of(good, wrong) if mode == "any" else wrong if option == bad else good
        argv += [option, draw(value)]
    for flag in draw(st.lists(st.sampled_from(flags), unique=True, max_size=2)) if flags else []:
        argv.append(flag)
    return argv


def _pair(good, bad=None):
    return (good, number if bad is None else bad)


@st.composite
def simulate_args(draw, files):
    model = draw(st.sampled_from(["flexible", "rigid", "rigid-block", "linear"]))
    table = {
        "--zeta": _pair(_g(0, 0.3)),
        "--g": _pair(_g(1, 20)),
        "--wavelet": _pair(
            st.tuples(_g(0.05, 1), _g(1, 8), _g(0.5, 3), _g(-3, 3)).map(",".join),
            st.lists(number, min_size=3, max_size=6).map(",".join),
        ),
        "--pulse": _pair(st.sampled_from(["sine", "cosine", "rect"]), st.sampled_from(["triangle", ""])),
        "--amplitude": _pair(_g(-3, 3)),
        "--omega": _pair(_g(0.5, 10)),
        "--duration": _pair(_g(0.1, 3)),
        "--record": _pair(st.sampled_from(files["records"]), st.sampled_from(files["records"])),
        "--vertical": _pair(
            st.sampled_from([files["records"][0], files["falling"]]), st.sampled_from(files["records"])
        ),
        "--impact": _pair(
            st.sampled_from(["rigid", "momentum", "sticking"]), st.sampled_from(["restitution", "elastic"])
        ),
        "--restitution": _pair(_g(0, 1)),
        "--t-end": _pair(_g(0.1, 30)),
        "--rtol": _pair(st.sampled_from(["1e-4", "1e-6", "1e-8"]), st.one_of(number, st.just("0.5"))),
        "--plot": _pair(st.just(files["png"][0]), st.sampled_from(files["png"][1:])),
        "--model": _pair(st.just(model), st.sampled_from(["elastic", "flexible", "rigid", "linear"])),
    }
    geometry = {
        "flexible": ["--p", "--alpha", "--omega-n-over-p"],
        "rigid": ["--H", "--B"],
        "rigid-block": ["--p", "--alpha"],
        "linear": ["--omega-n"],
    }[model]
    table.update(
        {
            "--H": _pair(_g(1, 30), positive),
            "--B": _pair(_g(0.5, 5), positive),
            "--omega-n": _pair(_g(1, 50), positive),
            "--p": _pair(_g(0.3, 5), positive),
            "--alpha": _pair(_g(0.05, 0.5)),
            "--omega-n-over-p": _pair(_g(1, 50), positive),
        }
    )
    required = ["--model", *geometry] if draw(st.booleans()) else ["--model"]
    return ["simulate", *_options(draw, table, ["--json"], required)]


def _sweep_options(files):
    return {
        "--omega-over-p": _pair(_grid(0.5, 8)),
        "--amplitude": _pair(_grid(0.05, 1.5)),
        "--alpha": _pair(_g(0.05, 0.5)),
        "--zeta": _pair(_g(0, 0.3)),
        "--impact": _pair(st.sampled_from(["rigid", "momentum", "sticking"]), st.sampled_from(["restitution", "x"])),
        "--restitution": _pair(_g(0, 1)),
        "--out": _pair(st.just(files["nc"][0]), st.sampled_from(files["nc"])),
        "--plot": _pair(st.just(files["png"][0]), st.sampled_from(files["png"])),
        "--workers": _pair(st.sampled_from(["1", "2"]), count),
        "--cache": _pair(st.just(files["cache"][0]), st.sampled_from(files["cache"])),
    }


def _tiny(argv, defaults):
    """Add the options of ``defaults`` that ``argv`` lacks (the CLI's default grids are large)."""
    for option, value in defaults.items():
        if option not in argv:
            argv += [option, value]
    return argv


@st.composite
def map_args(draw, files):
    table = {
        **_sweep_options(files),
        "--bin": _pair(st.sampled_from(["1A", "3C", "5D"]), st.sampled_from(["9Z", "", "rigid"])),
        "--gamma": _pair(_g(0.5, 4), positive),
        "--phi": _pair(_g(-1, 3)),
        "--omega-n-over-p": _pair(
            st.one_of(_g(1, 50), st.sampled_from(["rigid", "rigid-block"])), st.one_of(positive, st.just("4,10"))
        ),
        "--omega-n": _pair(_grid(1, 60)),
    }
    mode = draw(st.sampled_from([["--bin"], ["--gamma", "--phi"], ["--all-bins"], ["--sdm", "--bin"]]))
    flags = [m for m in mode if m in ("--all-bins", "--sdm")]
    required = ["--out"] + [m for m in mode if m not in flags] + ([] if "--sdm" in mode else ["--omega-n-over-p"])
    argv = ["map", *flags, *_options(draw, table, ["--all-bins", "--sdm", "--no-cache"], required)]
    return _tiny(
        argv,
        {"--omega-over-p": "1:4:2", "--amplitude": "0.3:1:2", **({"--omega-n": "2:50:3"} if "--sdm" in argv else {})},
    )


@st.composite
def exceedance_args(draw, files):
    normal = st.tuples(_g(-1, 3), _g(0.1, 2)).map(",".join)
    table = {
        **_sweep_options(files),
        "--omega-n-over-p": _pair(
            st.one_of(_g(1, 50), st.sampled_from(["rigid", "4,rigid"])),
            st.one_of(positive, st.sampled_from(["4,-1", ""])),
        ),
        "--x": _pair(
            st.lists(_g(0, 3), min_size=1, max_size=3).map(",".join),
            st.lists(number, min_size=1, max_size=3).map(",".join),
        ),
        "--gamma-normal": _pair(normal, st.lists(number, min_size=1, max_size=3).map(",".join)),
        "--phi-normal": _pair(
            normal,
            st.one_of(
                st.lists(number, min_size=1, max_size=3).map(",".join),
                st.sampled_from(["0,inf", "0,1e-300", "100,0.1"]),
            ),
        ),
    }
    table.pop("--omega-over-p"), table.pop("--amplitude"), table.pop("--workers")
    argv = ["exceedance", *_options(draw, table, ["--no-cache"], ["--omega-n-over-p", "--x", "--out"])]
    # the exceedance integrates over 20 bins: one grid point keeps it short
    return [*argv, "--omega-over-p", "2:2:1", "--amplitude", "0.8:0.8:1"]


@st.composite
def spectrum_args(draw, files):
    wavelet = st.tuples(_g(0.05, 1), _g(1, 8), _g(0.5, 3), _g(-3, 3)).map(lambda v: "wavelet:" + ",".join(v))
    bad_wavelet = st.lists(number, min_size=3, max_size=5).map(lambda v: "wavelet:" + ",".join(v))
    table = {
        "--p": _pair(_g(0.3, 5), positive),
        "--alpha": _pair(_g(0.05, 0.5)),
        "--zeta": _pair(_g(0, 0.3)),
        "--omega-n": _pair(_grid(1, 60)),
        "--impact": _pair(st.sampled_from(["rigid", "momentum"]), st.sampled_from(["restitution", "x"])),
        "--restitution": _pair(_g(0, 1)),
        "--g": _pair(_g(1, 20)),
        "--plot": _pair(st.just(files["png"][0]), st.sampled_from(files["png"])),
        "--workers": _pair(st.sampled_from(["1", "2"]), count),
        "--cache": _pair(st.just(files["cache"][0]), st.sampled_from(files["cache"])),
    }
    record = draw(st.one_of(st.sampled_from(files["records"]), wavelet, bad_wavelet))
    argv = ["spectrum", record, *_options(draw, table, ["--linear", "--json", "--no-cache"])]
    return _tiny(argv, {"--omega-n": "2:50:3"})


@st.composite
def ground_args(draw, files):
    command = draw(st.sampled_from(["ims", "fit", "records", "cache", "paper", "derive"]))
    if command in ("ims", "fit"):
        argv = [command, draw(st.sampled_from(files["records"]))]
        if command == "fit":
            argv += _options(
                draw,
                {
                    "--plot": _pair(st.just(files["png"][0]), st.sampled_from(files["png"])),
                    "--pulses": _pair(st.sampled_from(["1", "2"]), count),
                },
            )
        return argv + draw(st.lists(st.just("--json"), max_size=1))
    if command == "records":
        return [
            "records",
            *draw(st.sampled_from([["list"], ["list", "--set", "farfield"], ["list", "--set", "x"], [], ["show"]])),
        ]
    if command == "cache":
        return [
            "cache",
            *draw(st.sampled_from([["info"], ["info", "--json"], ["clear"], ["clear", "--engine"], ["wipe"], []])),
        ]
    if command == "paper":  # figures that do not exist, with options: refused before any work
        figure = draw(st.sampled_from(["99", "", "table3", "1", "2.5"]))
        return [
            "paper",
            figure,
            *_options(
                draw,
                {
                    "--workers": _pair(count),
                    "--out": _pair(st.sampled_from(files["nc"])),
                    "--cache": _pair(st.sampled_from(files["cache"])),
                },
                ["--quick", "--no-cache"],
            ),
        ]
    return ["derive", *draw(st.sampled_from([["--bogus"], ["--out"], ["--check", "--bogus"]]))]


NUMERICAL_FAILURE = re.compile(
    r"integration failed|does not apply beyond|no working C compiler|"
    r"compiling the engine failed|every one of the \d+ cases failed"
)
EXAMPLES = {"count": 0}


class _Hang(Exception):
    pass


def _run_cli(argv, capsys):
    """(status, stdout, stderr) of ``rocking ARGV`` in this process; a run over 60 s is a hang."""

    def alarm(*_):
        raise _Hang(f"`rocking {' '.join(argv)}` ran for more than 60 s")

    timer = hasattr(signal, "SIGALRM")  # not on Windows
    previous = signal.signal(signal.SIGALRM, alarm) if timer else None
    if timer:
        signal.alarm(60)
    try:
        status = main(argv)
    except SystemExit as exc:
        status = exc.code
    finally:
        if timer:
            signal.alarm(0)
            signal.signal(signal.SIGALRM, previous)
    out = capsys.readouterr()
    return status, out.out, out.err


@pytest.fixture(scope="module", autouse=True)
def _engine_built():
    """The engine compiled before the fuzzing: on a fresh cache the first command prints the
    one-time compile notice on stderr, which is not output of the command under test."""
    from rocking._engine import build

    build.load()


def _check(argv, capsys):
    EXAMPLES["count"] += 1
    status, out, err = _run_cli(argv, capsys)
    EXAMPLES[(argv[0], status)] = EXAMPLES.get((argv[0], status), 0) + 1
    where = f"`rocking {' '.join(argv)}` -> {status}:\n{err}"
    assert "Traceback" not in err, where
    messages = [line for line in err.splitlines() if line.strip() and ": warning: " not in line]
    if status == 0:
        assert not messages, where
        if argv[0] in ("simulate", "ims", "fit"):
            assert not re.search(r"\bnan\b", out, re.IGNORECASE), f"{where}\nnan in the output:\n{out}"
    elif status == 2:
        assert len(messages) == 1 and ("error" in messages[0]), where
    elif status == 1:
        assert len(messages) == 1 and ": failed: " in messages[0] and NUMERICAL_FAILURE.search(messages[0]), where
    else:
        pytest.fail(f"exit status {status}: {where}")


_FUZZ = dict(
    suppress_health_check=[
        HealthCheck.too_slow,
        HealthCheck.function_scoped_fixture,
        HealthCheck.data_too_large,
        HealthCheck.filter_too_much,
    ],
    deadline=None,
)


@pytest.mark.parametrize(
    "strategy",
    [simulate_args, map_args, exceedance_args, spectrum_args, ground_args],
    ids=["simulate", "map", "exceedance", "spectrum", "ground-cache-paper-derive"],
)
def test_the_command_line_never_tracebacks(strategy, files, capsys, monkeypatch, tmp_path):
    monkeypatch.setenv("ROCKING_CACHE", os.environ.get("ROCKING_CACHE") or str(tmp_path))
    monkeypatch.chdir(files["dir"])  # `paper --out ''` and friends write here, not in the repository

    @settings(**_FUZZ)
    @given(st.data())
    def fuzz(data):
        argv = data.draw(strategy(files))
        if not _fast_enough(argv):
            return
        _check(argv, capsys)

    fuzz()


def test_the_fuzz_changed_nothing_it_did_not_write(files):
    """After every fuzz example: the user's files among the targets are as they were (a FIFO a
    FIFO, a link a link to the same file), and no file of the repository changed or appeared."""
    if EXAMPLES["count"] == 0:
        pytest.skip("run with the fuzz tests")
    d = files["dir"]
    assert {name: _kind_and_bytes(d / name) for name in files["protected"]} == files["protected"]
    assert _tree_state(REPOSITORY) == files["repository"]


def test_the_fuzz_test_ran_examples():
    """The count of examples the fuzz tests ran in this session (at least the default profile's)."""
    if EXAMPLES["count"] == 0:
        pytest.skip("run with the fuzz tests")
    print(
        f"fuzz examples run: {EXAMPLES['count']}; by (command, exit status): "
        f"{dict(sorted((k, v) for k, v in EXAMPLES.items() if k != 'count'))}"
    )
    assert EXAMPLES["count"] >= 5 * 20
