"""Hostile MCAP files (made from the committed sample bag, see ``hostile_bags.py``) given to
``orient-bag``, ``orient-replay`` and the bag reader: each tool exits 2 with one line on stderr,
within bounded time and memory, never a traceback; the reader raises BagReadError, or, for a
file cut short (what a killed recorder leaves), returns what precedes the cut, marked
truncated."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import hostile_bags as hb
import pytest
from ros_helpers import next_domain_id, ros_env

from orient_planner_pkg.recording.bag_reader import read_bag
from orient_planner_pkg.recording.bag_repair import repair_bag
from orient_planner_pkg.recording.errors import BagReadError

BIN = Path(sys.executable).parent
#: bounds of one tool run on one hostile file: seconds (generous: the machine is shared) and
#: peak resident memory (a 1 GiB bomb must never be decompressed)
TIME_LIMIT_S = 60.0
MEMORY_LIMIT_MB = 400


def _with_data_crcs(tmp: Path) -> bytes:
    """The sample bag as today's writer writes it: with the data section's CRC as well."""
    out = tmp / "crc.mcap"
    repair_bag(hb.SAMPLE, out)
    return out.read_bytes()


def _flipped_anywhere(seed: int) -> Callable[[Path], bytes]:
    import random

    def make(tmp: Path) -> bytes:
        data = bytearray(_with_data_crcs(tmp))
        rng = random.Random(seed)
        i = rng.randrange(len(data))
        data[i] ^= 1 << rng.randrange(8)
        return bytes(data)

    return make


CASES: dict[str, Callable[[Path], bytes]] = {
    "zero-length": lambda _t: b"",
    "cut inside the magic": lambda _t: hb.sample()[:5],
    "cut at 10%": lambda _t: hb.truncated(0.1),
    "cut at 50%": lambda _t: hb.truncated(0.5),
    "cut just before the end": lambda _t: hb.truncated(0.999),
    "4 bits flipped (seed 1)": lambda _t: hb.bit_flipped(1),
    "4 bits flipped (seed 3)": lambda _t: hb.bit_flipped(3),
    "one bit flipped anywhere in a CRC'd bag (seed 5)": _flipped_anywhere(5),
    "one bit flipped anywhere in a CRC'd bag (seed 8)": _flipped_anywhere(8),
    "one bit flipped anywhere in a CRC'd bag (seed 13)": _flipped_anywhere(13),
    "a chunk claiming 2^62 bytes": lambda _t: hb.lying_length(0x06, 2**62),
    "a chunk claiming 10 MB past the end": lambda _t: hb.lying_length(0x06, 10**7),
    "a chunk claiming 40 bytes": lambda _t: hb.lying_length(0x06, 40),
    "a schema claiming 3 bytes": lambda _t: hb.lying_length(0x03, 3),
    "zstd bomb: 1 GiB of zeros": lambda _t: hb.bomb("zstd", hb.GIB, hb.GIB),
    "lz4 bomb: 1 GiB of zeros": lambda _t: hb.bomb("lz4", hb.GIB, hb.GIB),
    "zstd chunk claiming 1 MiB holding 256 MiB": lambda _t: hb.bomb("zstd", hb.MIB, 256 * hb.MIB),
    "lz4 chunk claiming 1 MiB holding 256 MiB": lambda _t: hb.bomb("lz4", hb.MIB, 256 * hb.MIB),
    "zstd 200 MiB under the size cap": lambda _t: hb.bomb("zstd", 200 * hb.MIB, 200 * hb.MIB),
    "a chunk of zeros": lambda _t: hb.bomb("zstd", 65536, 65536),
    "schema text that does not fit the data": hb.schema_text_mismatch,
    "schema of another type": hb.schema_type_mismatch,
}
#: files a killed recorder could have left: the reader returns their readable prefix
CUT = {"cut at 10%", "cut at 50%", "cut just before the end"}
#: the cases the command-line tools get (one or two of each kind; the reader gets all)
TOOL_CASES = [
    "zero-length",
    "cut at 50%",
    "4 bits flipped (seed 1)",
    "one bit flipped anywhere in a CRC'd bag (seed 13)",
    "a chunk claiming 2^62 bytes",
    "a chunk claiming 40 bytes",
    "zstd bomb: 1 GiB of zeros",
    "lz4 chunk claiming 1 MiB holding 256 MiB",
    "zstd 200 MiB under the size cap",
    "schema text that does not fit the data",
    "schema of another type",
]


@pytest.fixture(scope="module")
def hostile_files(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    root = tmp_path_factory.mktemp("hostile-bags")
    files = {}
    for i, (name, make) in enumerate(CASES.items()):
        work = root / f"work{i}"
        work.mkdir()
        path = root / f"case{i}.mcap"
        path.write_bytes(make(work))
        files[name] = path
    return files


#: Runs the tool as its own child and writes that child's peak RSS (KiB) to argv[1]. The tool
#: is not started from pytest itself: a child forked from a process keeps that process's
#: high-water RSS in its own ``ru_maxrss`` (Linux carries it over the exec), so late in a full
#: run every child of pytest "peaked" at pytest's own 400+ MB. Forked from this small Python,
#: the number is the tool's.
_MEASURER = (
    "import resource, subprocess, sys\n"
    "code = subprocess.call(sys.argv[2:])\n"
    "peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss\n"
    "open(sys.argv[1], 'w').write(str(peak))\n"
    "sys.exit(code if code >= 0 else 128 - code)\n"
)


def _run_measured(argv: list[str], env: dict[str, str]) -> tuple[int, str, float, float]:
    """Exit code, stderr, seconds and peak RSS (MB) of the tool run in its own session."""
    t0 = time.monotonic()
    stem = Path(os.environ.get("TMPDIR", "/tmp")) / f"hostile-{os.getpid()}-{time.time_ns()}"
    err_path, rss_path = stem.with_suffix(".err"), stem.with_suffix(".rss")
    with err_path.open("wb") as err_file:
        proc = subprocess.Popen(
            [sys.executable, "-c", _MEASURER, str(rss_path), *argv],
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=err_file,
            start_new_session=True,
        )
        try:
            proc.wait(timeout=TIME_LIMIT_S)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, 9)
            proc.wait()
            pytest.fail(f"{argv[0]} did not finish within {TIME_LIMIT_S} s")
    text = err_path.read_text(errors="replace")
    err_path.unlink()
    peak_kib = float(rss_path.read_text())
    rss_path.unlink()
    return proc.returncode, text, time.monotonic() - t0, peak_kib / 1024


@pytest.mark.parametrize("tool", ["orient-bag", "orient-replay"])
@pytest.mark.parametrize("case", TOOL_CASES)
def test_a_hostile_bag_gets_one_line_and_exit_2_in_bounded_time_and_memory(
    hostile_files: dict[str, Path], case: str, tool: str
) -> None:
    env = ros_env(next_domain_id())
    code, err, seconds, rss_mb = _run_measured([str(BIN / tool), str(hostile_files[case])], env)
    lines = err.strip().splitlines()
    assert code == 2, err
    assert len(lines) == 1 and lines[0].startswith(f"{tool}: "), err
    assert "Traceback" not in err and len(lines[0]) < 500
    assert seconds < TIME_LIMIT_S
    assert rss_mb < MEMORY_LIMIT_MB, f"peak RSS {rss_mb:.0f} MB"


@pytest.mark.parametrize("case", list(CASES))
def test_the_reader_raises_a_one_line_error_or_returns_the_prefix_of_a_cut_file(
    hostile_files: dict[str, Path], case: str
) -> None:
    from orient_planner_pkg.recording.bag_reader import Decoders

    try:
        bag = read_bag(hostile_files[case])
        decoders = Decoders(bag)
        for message in bag.messages:
            decoders.decode(message)
    except BagReadError as err:
        assert "\n" not in str(err) and len(str(err)) < 500
        return
    assert case in CUT, f"{case}: read without an error"
    sample = read_bag(hb.SAMPLE).messages
    assert bag.truncated and bag.messages == sample[: len(bag.messages)]


def test_repair_keeps_the_readable_prefix_of_a_damaged_bag(tmp_path: Path) -> None:
    damaged = tmp_path / "flipped.mcap"
    damaged.write_bytes(hb.bit_flipped(1))
    with pytest.raises(BagReadError):
        read_bag(damaged)
    summary = repair_bag(damaged, tmp_path / "fixed.mcap")
    fixed = read_bag(tmp_path / "fixed.mcap")
    assert not fixed.truncated and len(fixed.messages) == summary.message_count
    assert fixed.messages == read_bag(hb.SAMPLE).messages[: len(fixed.messages)]
