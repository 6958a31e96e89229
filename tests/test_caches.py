"""The caches can't lie: damaged sweep chunks and engine builds are detected and recomputed, writes
are atomic, and the user can see and clear what is cached (`rocking cache info/clear`)."""

import json
import os
import stat
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from rocking import Execution, caches, sweep
from rocking._engine import build as engine
from rocking._engine import layout as L

from cli_helper import run


def _cases():
    coords = dict(omega_n_over_p=[4.0, 24.0], omega_over_p=[2.0, 5.0], amplitude=[0.4, 1.2], gamma=1.0, phi=0.3)
    return sweep.wavelet_cases(coords, alpha=0.15, zeta=0.05)


@pytest.fixture(scope="module")
def fresh():
    """The summaries of a run that used no cache."""
    return sweep.run_sweep(_cases(), execution=Execution(use_cache=False, chunk_size=4)).summaries


def _flip_bit(path):
    data = bytearray(path.read_bytes())
    data[len(data) // 2] ^= 0x10  # a bit inside the summaries: the values still load as floats
    path.write_bytes(bytes(data))


def _truncate(path):
    path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])


def _zero_bytes(path):
    path.write_bytes(b"")  # what a power loss leaves of a file that was never fsynced


def _all_zero(path):
    path.write_bytes(bytes(path.stat().st_size))


def _foreign_npy(path):
    with open(path, "wb") as f:  # the right shape, written by someone else (float32, no checksum)
        np.save(f, np.zeros((4, L.SUM.n), dtype=np.float32))


def _valid_nan_entry(path):
    # a checksum that matches, over rows no engine run can give: never kept as "failed"
    key = path.stem
    path.write_bytes(sweep._encode_entry(key, np.full((4, L.SUM.n), np.nan)))


def _other_key(path):
    # a correct entry of another chunk copied to this name: the key enters the checksum
    path.write_bytes(sweep._encode_entry("0" * 32, np.zeros((4, L.SUM.n))))


def _fifo(path):
    if not hasattr(os, "mkfifo"):
        pytest.skip("no FIFOs on this platform")
    path.unlink()
    os.mkfifo(path)  # opening it for reading would wait for a writer for ever


def _folder(path):
    path.unlink()
    path.mkdir()


def _symlink(path):
    # a link to a file of the user's: following it would replace their file
    target = path.parent / "users-notes.txt"
    target.write_text("mine\n")
    path.unlink()
    path.symlink_to(target)


DAMAGES = [
    _flip_bit,
    _truncate,
    _zero_bytes,
    _all_zero,
    _foreign_npy,
    _valid_nan_entry,
    _other_key,
    _fifo,
    _folder,
    _symlink,
]
#: Damages that are not regular files: never replaced (rocking.outputs), said, and the sweep goes on.
NOT_REPLACED = (_fifo, _folder, _symlink)


@pytest.mark.parametrize("damage", DAMAGES, ids=[d.__name__.strip("_") for d in DAMAGES])
def test_a_damaged_chunk_is_recomputed_and_the_result_equals_a_fresh_run(tmp_path, fresh, damage):
    cases = _cases()
    sweep.run_sweep(cases, execution=Execution(cache_dir=tmp_path, chunk_size=4))
    entries = sorted(tmp_path.glob("*" + sweep.CHUNK_SUFFIX))
    assert len(entries) == 2
    damage(entries[0])
    if damage in NOT_REPLACED:
        with pytest.warns(RuntimeWarning, match="cannot write the sweep cache"):
            again = sweep.run_sweep(cases, execution=Execution(cache_dir=tmp_path, chunk_size=4))
    else:
        again = sweep.run_sweep(cases, execution=Execution(cache_dir=tmp_path, chunk_size=4))
    assert again.n_cached_chunks == 1 and again.n_computed_chunks == 1
    np.testing.assert_array_equal(again.summaries, fresh)
    if damage not in NOT_REPLACED:
        third = sweep.run_sweep(cases, execution=Execution(cache_dir=tmp_path, chunk_size=4))
        assert third.n_cached_chunks == 2  # the damaged entry was replaced by a good one
        np.testing.assert_array_equal(third.summaries, fresh)
    elif damage is _symlink:
        assert (tmp_path / "users-notes.txt").read_text() == "mine\n" and entries[0].is_symlink()


def test_a_bit_flipped_entry_no_longer_changes_the_result(tmp_path, fresh):
    """Regression: a flipped bit in a chunk moved theta/alpha (10.47 -> 10.58) and was used."""
    cases = _cases()
    sweep.run_sweep(cases, execution=Execution(cache_dir=tmp_path, chunk_size=8))
    (entry,) = tmp_path.glob("*" + sweep.CHUNK_SUFFIX)
    data = bytearray(entry.read_bytes())
    offset = len(sweep._MAGIC) + 16 + 8 * L.SUM["THETA_MAX"]
    data[offset + 5] ^= 0x01  # theta_max of the first case, a small change of its value
    entry.write_bytes(bytes(data))
    np.testing.assert_array_equal(
        sweep.run_sweep(cases, execution=Execution(cache_dir=tmp_path, chunk_size=8)).summaries[:8], fresh
    )


def test_chunks_do_not_depend_on_the_number_of_workers(tmp_path):
    """Regression: the default chunk size depended on --workers, so a sweep resumed with other
    workers recomputed everything."""
    coords = dict(
        omega_n_over_p=4.0, omega_over_p=np.linspace(2, 6, 12), amplitude=np.linspace(0.3, 1.2, 8), gamma=1.0, phi=0.0
    )
    cases = sweep.wavelet_cases(coords, alpha=0.15)
    first = sweep.run_sweep(cases, execution=Execution(workers=1, cache_dir=tmp_path))
    for workers in (2, 3):
        again = sweep.run_sweep(cases, execution=Execution(workers=workers, cache_dir=tmp_path))
        assert again.n_computed_chunks == 0 and again.n_cached_chunks == first.n_computed_chunks
        np.testing.assert_array_equal(again.summaries, first.summaries)


def test_entries_are_written_atomically_and_readable_by_the_user(tmp_path):
    sweep.run_sweep(_cases(), execution=Execution(cache_dir=tmp_path, chunk_size=4))
    assert not list(tmp_path.glob(".tmp-*"))
    for entry in tmp_path.iterdir():
        assert stat.S_IMODE(entry.stat().st_mode) & 0o644 == 0o644 & ~caches._UMASK


def test_an_unwritable_cache_warns_and_the_sweep_goes_on(tmp_path, fresh):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    with pytest.warns(RuntimeWarning, match="cannot write the sweep cache"):
        result = sweep.run_sweep(_cases(), execution=Execution(cache_dir=blocker / "sweeps", chunk_size=4))
    np.testing.assert_array_equal(result.summaries, fresh)


def test_bad_chunk_size_or_workers_is_a_value_error():
    for kwargs in (dict(chunk_size=0), dict(chunk_size=2.5), dict(workers=0), dict(workers="two")):
        with pytest.raises(ValueError):
            sweep.run_sweep(_cases(), execution=Execution(use_cache=False, **kwargs))
    with pytest.raises(ValueError, match="Execution"):
        sweep.run_sweep(_cases(), execution={"workers": 2})


# ---- the output file ----------------------------------------------------------------------------


def test_the_netcdf_output_is_written_atomically(tmp_path, monkeypatch):
    import xarray as xr

    from rocking.history import write_netcdf

    path = tmp_path / "map.nc"
    ds = xr.Dataset({"a": ("x", np.arange(3.0))})
    write_netcdf(xr.Dataset({"a": ("x", np.zeros(2))}), path)  # the previous result, rocking's
    previous = path.read_bytes()

    def dies(*args):
        raise OSError("disk full")

    monkeypatch.setattr(caches.os, "replace", dies)
    with pytest.raises(OSError):
        write_netcdf(ds, path)
    assert path.read_bytes() == previous and os.listdir(tmp_path) == ["map.nc"]
    monkeypatch.undo()
    write_netcdf(ds, path)
    np.testing.assert_array_equal(xr.load_dataset(path, engine="scipy").a.values, ds.a.values)


# ---- where the caches are, info and clear -------------------------------------------------------


def test_the_cache_root_follows_the_platform_unless_rocking_cache_is_set(monkeypatch, tmp_path):
    import platformdirs

    monkeypatch.delenv("ROCKING_CACHE", raising=False)
    assert caches.cache_root() == caches.Path(platformdirs.user_cache_dir("rocking", appauthor=False)).absolute()
    monkeypatch.setenv("ROCKING_CACHE", "  ")  # blank: as if unset
    assert caches.cache_root().is_absolute() and "rocking" in str(caches.cache_root())
    monkeypatch.setenv("ROCKING_CACHE", str(tmp_path / "c"))
    assert caches.cache_root() == tmp_path / "c" and engine.cache_root() == tmp_path / "c"
    assert sweep.default_cache_dir() == tmp_path / "c" / "sweeps"


def test_cache_info_and_clear(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("ROCKING_CACHE", str(tmp_path))
    sweep.run_sweep(_cases(), execution=Execution(chunk_size=4))  # into <root>/sweeps
    build = tmp_path / "engine" / "0123456789abcdef0123"  # a build key's form
    build.mkdir(parents=True)
    (build / "engine.so").write_bytes(b"x" * 100)
    (build / "compiler.txt").write_text("cc: gcc (Debian 12.2.0-14) 12.2.0\nCopyright\n")
    (tmp_path / "notes.txt").write_text("the user's own file")

    status, out, err = run(["cache", "info", "--json"], capsys)
    info = json.loads(out)
    assert status == 0 and info["root"] == str(tmp_path)
    by_name = {e["name"]: e for e in info["entries"]}
    assert by_name["sweeps"]["files"] == 2 and by_name["sweeps"]["kind"] == "sweep chunks"
    assert by_name["engine"]["builds"] == [
        {"key": "0123456789abcdef0123", "compiler": "cc: gcc (Debian 12.2.0-14) 12.2.0"}
    ]
    assert by_name["notes.txt"]["kind"] == "not made by rocking"
    assert info["total_bytes"] == sum(e["bytes"] for e in info["entries"])
    status, out, err = run(["cache", "info"], capsys)
    assert status == 0 and str(tmp_path) in out and "sweep chunks" in out and "gcc" in out

    status, out, err = run(["cache", "clear"], capsys)  # no --yes: says what would go, deletes nothing
    assert status == 2 and "--yes" in err and len(err.splitlines()) == 1
    assert (tmp_path / "sweeps").is_dir()
    status, out, err = run(["cache", "clear", "--sweeps", "--yes"], capsys)
    assert status == 0 and not (tmp_path / "sweeps").exists() and (tmp_path / "engine").exists()
    status, out, err = run(["cache", "clear", "--yes"], capsys)
    assert status == 0 and not (tmp_path / "engine").exists()
    assert (tmp_path / "notes.txt").read_text() == "the user's own file"  # never the user's files
    status, out, err = run(["cache", "info"], capsys)
    assert status == 0


# ---- the compiled engine ------------------------------------------------------------------------

_RUN = textwrap.dedent("""
    import json, rocking as R
    s = R.FlexibleStructure.from_dimensionless(1, 0.15, 10, 0.05)
    r = R.simulate(s, R.MPWavelet(0.2, 4, 1, 0))
    print(json.dumps([r.theta_max, r.n_impacts]))
""")


def _python(code, cache, **env):
    environment = dict(os.environ, ROCKING_CACHE=str(cache), **env)
    return subprocess.run([sys.executable, "-c", code], env=environment, capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """A cache with the engine built in it, and the numbers of that build."""
    cache = tmp_path_factory.mktemp("engine-cache")
    proc = _python(_RUN, cache)
    assert proc.returncode == 0, proc.stderr
    assert "compiling the engine" in proc.stderr  # the first run says so
    (library,) = (cache / "engine").glob("*/engine.so")
    return cache, library, proc.stdout


def _copy_cache(built, tmp_path):
    import shutil

    cache, library, numbers = built
    shutil.copytree(cache, tmp_path / "cache")
    return tmp_path / "cache", tmp_path / "cache" / library.relative_to(cache), numbers


def test_a_built_engine_loads_without_compiling_or_a_compiler(built, tmp_path):
    """Regression: every load ran `cc --version`, so a machine without cc could not simulate."""
    cache, _library, numbers = _copy_cache(built, tmp_path)
    # the same compiler name (it is part of the key), but nothing on PATH to run
    proc = _python(_RUN, cache, CC=os.environ.get("CC", "cc"), PATH=str(tmp_path / "empty"))
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == numbers and "compiling" not in proc.stderr


@pytest.mark.parametrize(
    "damage",
    # each rebuilds the engine in a subprocess: one in the main suite, the others in the slow group
    ["truncated", *(pytest.param(d, marks=pytest.mark.slow) for d in ("random bytes", "empty", "digest", "fifo"))],
)
def test_a_damaged_engine_library_is_rebuilt(built, tmp_path, damage):
    """Regression: a half-truncated library died with a bus error, random bytes with a traceback."""
    cache, library, numbers = _copy_cache(built, tmp_path)
    if damage == "truncated":
        library.write_bytes(library.read_bytes()[: library.stat().st_size // 2])
    elif damage == "random bytes":
        library.write_bytes(np.random.default_rng(1).bytes(library.stat().st_size))
    elif damage == "empty":
        library.write_bytes(b"")
    elif damage == "digest":
        (library.parent / "engine.sha256").write_text("0" * 64 + "  engine.so\n")
    else:  # a FIFO where the digest should be: reading it must not wait for a writer
        if not hasattr(os, "mkfifo"):
            pytest.skip("no FIFOs on this platform")
        (library.parent / "engine.sha256").unlink()
        os.mkfifo(library.parent / "engine.sha256")
    proc = _python(_RUN, cache)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == numbers and "compiling the engine" in proc.stderr
    if damage == "fifo":  # never replaced: built for the run elsewhere, and said
        assert stat.S_ISFIFO(os.lstat(library.parent / "engine.sha256").st_mode)
        assert "is not a regular file" in proc.stderr and "for this run" in proc.stderr
    else:
        assert _python(_RUN, cache).stderr == ""  # and verified, it is reused


def test_without_a_compiler_the_first_run_says_what_to_install(tmp_path):
    code = "import sys; from rocking.cli import main; sys.exit(main(['simulate']))"
    proc = _python(code, tmp_path / "cache", CC="/nonexistent/cc")
    assert proc.returncode == 1
    lines = [line for line in proc.stderr.splitlines() if line.startswith("rocking simulate")]
    assert len(lines) == 1 and "install a C compiler" in lines[0] and "Traceback" not in proc.stderr


@pytest.mark.parametrize("kind", ["a file", "read-only"])
def test_an_unwritable_cache_root_falls_back_to_a_temporary_build(tmp_path, kind):
    root = tmp_path / "root"
    if kind == "a file":
        root.write_text("not a folder")
    else:
        root.mkdir()
        root.chmod(0o555)
        if os.access(root, os.W_OK):
            pytest.skip("running as a user who can write anywhere (root)")
    try:
        proc = _python(_RUN, root)
    finally:
        if root.is_dir():
            root.chmod(0o755)
    assert proc.returncode == 0, proc.stderr
    assert "cannot be written" in proc.stderr and "Traceback" not in proc.stderr


@pytest.mark.slow  # two processes compile the engine at once
def test_concurrent_first_builds_are_safe(tmp_path):
    """Regression: the first build renamed files through fixed temporary names."""
    environment = dict(os.environ, ROCKING_CACHE=str(tmp_path))
    procs = [
        subprocess.Popen(
            [sys.executable, "-c", _RUN], env=environment, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
        )
        for _ in range(3)
    ]
    outs = [p.communicate(timeout=300) for p in procs]
    assert [p.returncode for p in procs] == [0, 0, 0], [e for _, e in outs]
    assert len({o for o, _ in outs}) == 1
    (build,) = (tmp_path / "engine").iterdir()
    assert engine._verified(build) is not None
    assert not [p for p in build.iterdir() if p.name.startswith(".")]  # no temporary left behind


def test_the_library_key_runs_no_compiler_and_follows_cc(monkeypatch):
    def no_subprocess(*args, **kwargs):
        raise AssertionError("library_key ran a program")

    monkeypatch.setattr(engine.subprocess, "run", no_subprocess)
    monkeypatch.delenv("CC", raising=False)
    base = engine.library_key("engine", "kernels")
    monkeypatch.setenv("CC", "clang")
    assert engine.library_key("engine", "kernels") != base
    monkeypatch.setenv("CC", " ")  # blank: the default
    assert engine.library_key("engine", "kernels") == base
