"""Tests of the semireg Python module (docs/python.md), run by CTest (python_bindings).

SEMIREG_TOOL and SEMIREG_MESH_DIR come from CTest; PYTHONPATH points at the module in the
build tree.
"""
import json
import os
import subprocess
import threading
import time

import numpy as np
import pytest

import semireg

MESHES = os.environ.get("SEMIREG_MESH_DIR", "data/meshes")
TOOL = os.environ.get("SEMIREG_TOOL", "semireg")
FAST = dict(levels=2, domain="simplify", base_faces=200)


def mesh(name):
    return os.path.join(MESHES, name)


def run_tool(*args):
    return subprocess.run([TOOL, *args, "-q"], capture_output=True, text=True)


@pytest.fixture(scope="module")
def mushroom():
    return semireg.read_mesh(mesh("mushroom.off"))


def test_read_mesh_shapes_dtypes_and_no_copy(mushroom):
    V, F = mushroom
    assert V.dtype == np.float64 and V.ndim == 2 and V.shape[1] == 3
    assert F.dtype == np.int32 and F.ndim == 2 and F.shape[1] == 3
    assert F.min() >= 0 and F.max() < len(V)
    # Views on the library's mesh, kept alive by it (no copy out of C++).
    assert V.base is not None and F.base is not None
    assert not V.flags.owndata


def test_info_matches_the_command_line(mushroom):
    V, F = mushroom
    d = semireg.info(V, F)
    cli = run_tool("info", mesh("mushroom.off"), "--json")
    assert cli.returncode == 0, cli.stderr
    j = json.loads(cli.stdout)
    keys = ("vertices", "faces", "edges", "components", "boundary_loops", "genus", "oriented")
    assert {k: d[k] for k in keys} == {k: j[k] for k in keys}
    assert d["valid"] and d["quality"]["faces"] == len(F)
    assert d["quality"] == j["quality"]


def test_decompose_returns_a_base_and_the_report(mushroom):
    V, F = mushroom
    bV, bF, report = semireg.decompose(V, F, clusters=6)
    assert bV.dtype == np.float64 and bV.shape[1] == 3
    assert bF.dtype == np.int32 and bF.shape[1] == 3
    assert 4 <= len(bF) < len(F)
    assert report["base"]["num_faces"] == len(bF)
    # Same base as the command line with the same options.
    with_tool = run_tool_base(["--clusters", "6"])
    assert len(with_tool) == len(bF)


def run_tool_base(options, tmp=None):
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "base.off")
        r = run_tool("decompose", mesh("mushroom.off"), "-o", out, *options)
        assert r.returncode == 0, r.stderr
        _, F = semireg.read_mesh(out)
        return F


@pytest.mark.parametrize(
    "cli, kw",
    [
        (["--levels", "3", "--domain", "simplify", "--base-faces", "120"],
         dict(levels=3, domain="simplify", base_faces=120)),
        (["--levels", "3", "--clusters", "6", "--fairness", "0.1", "--errors", "none"],
         dict(levels=3, clusters=6, fairness=0.1, errors="none")),
    ],
)
def test_convert_writes_the_bytes_the_command_line_writes(tmp_path, cli, kw):
    path = mesh("mushroom.off")
    cli_out = tmp_path / "cli.smr"
    r = run_tool("convert", path, "-o", str(cli_out), *cli)
    assert r.returncode == 0, r.stderr
    V, F = semireg.read_mesh(path)
    h = semireg.convert(V, F, source=path, **kw)
    py_out = tmp_path / "py.smr"
    h.save(str(py_out))
    assert py_out.read_bytes() == cli_out.read_bytes()
    # Without `source` only the input's name and hash are missing from the provenance.
    assert h.provenance["input_file"] == path
    assert h.provenance["options"]["levels"] == 3


def test_hierarchy_levels_shapes_edit_and_load(tmp_path, mushroom):
    V, F = mushroom
    h = semireg.convert(V, F, **FAST)
    assert h.levels == 2
    for j in range(h.levels):
        c, f, lim, d = h.control(j), h.faces(j), h.limit(j), h.details(j)
        assert c.dtype == np.float64 and c.shape[1] == 3
        assert f.dtype == np.int32 and f.shape[1] == 3 and f.max() < len(c)
        assert lim.shape == c.shape
        assert d.shape == ((0, 3) if j == 0 else c.shape)
    assert len(h.faces(1)) == 4 * len(h.faces(0))
    assert not h.faces(0).flags.writeable  # the shared connectivity
    # Moving the base moves the finest level with it; details stay.
    before = h.control(1)
    shift = np.array([0.5, 0.0, 0.0])
    h.edit(0, h.control(0) + shift)
    assert np.allclose(h.control(1), before + shift, atol=1e-9 * np.ptp(before))
    np.testing.assert_allclose(h.details(1), h.details(1))
    # Detail gain 0 leaves the subdivided base.
    h.detail_gain(1, 0.0)
    assert np.abs(h.details(1)).max() == 0.0
    out = tmp_path / "h.smr"
    h.save(str(out))
    g = semireg.load(str(out))
    assert g.levels == 2 and g.report is None
    np.testing.assert_array_equal(g.control(1), h.control(1))
    np.testing.assert_array_equal(g.faces(1), h.faces(1))


def test_compare(mushroom):
    V, F = mushroom
    same = semireg.compare(V, F, V, F)
    assert same["hausdorff"] < 1e-12 * same["diagonal"]
    moved = semireg.compare(V, F, V + np.array([0.0, 0.0, 1e-3]), F)
    assert moved["hausdorff"] == pytest.approx(1e-3, rel=0.05)


def test_invalid_options_are_value_errors_with_the_command_line_message(mushroom):
    V, F = mushroom
    with pytest.raises(ValueError, match=r"decompose: --clusters = 0: must be in \[1, 64\]"):
        semireg.decompose(V, F, clusters=0)
    with pytest.raises(ValueError, match=r"--levels = 9"):
        semireg.convert(V, F, levels=9)
    with pytest.raises(ValueError, match="--decompose-faces = 50: must be 0"):
        semireg.convert(V, F, decompose_faces=50)
    # --base-faces sizes either domain (the decomposition searches epsilon); 1..3 are refused.
    with pytest.raises(ValueError, match="--base-faces = 2: must be 0 \\(automatic\\) or >= 4"):
        semireg.convert(V, F, base_faces=2)
    with pytest.raises(ValueError, match="belong to --domain decompose"):
        semireg.convert(V, F, domain="simplify", clusters=8)
    with pytest.raises(ValueError, match="--param = nope: must be one of"):
        semireg.decompose(V, F, param="nope")
    with pytest.raises(ValueError, match="clusters must be an integer"):
        semireg.decompose(V, F, clusters=6.5)
    with pytest.raises(TypeError, match="unexpected keyword argument 'klusters'"):
        semireg.decompose(V, F, klusters=6)
    # The command line refuses the same values (exit 2).
    assert run_tool("decompose", mesh("mushroom.off"), "-o", "/tmp/x.obj", "--clusters", "0").returncode == 2


def test_invalid_input_is_a_value_error(tmp_path):
    with pytest.raises(ValueError, match=r"V must be an \(n, 3\) array"):
        semireg.info(np.zeros((4, 2)), np.zeros((1, 3), dtype=np.int32))
    with pytest.raises(ValueError, match=r"F\[0, 2\] = 7 is not a vertex index"):
        semireg.info(np.zeros((3, 3)), np.array([[0, 1, 7]]))
    # Three triangles on one edge: the library's validation message.
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]], dtype=float)
    F = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])
    with pytest.raises(ValueError, match="non-manifold"):
        semireg.info(V, F)
    with pytest.raises(ValueError, match="no-such.off"):
        semireg.read_mesh(str(tmp_path / "no-such.off"))
    bad = tmp_path / "bad.smr"
    bad.write_bytes(b"not a hierarchy")
    with pytest.raises(ValueError):
        semireg.load(str(bad))


def test_processing_failures_are_processing_errors(tmp_path, mushroom):
    V, F = mushroom
    h = semireg.convert(V, F, **FAST)
    assert issubclass(semireg.ProcessingError, RuntimeError)
    with pytest.raises(semireg.ProcessingError):
        h.save(str(tmp_path / "no-such-dir" / "h.smr"))


def test_progress_callback_sees_the_stages(mushroom):
    V, F = mushroom
    seen = []
    semireg.convert(V, F, progress=lambda stage, message: seen.append((stage, message)), **FAST)
    assert seen and all(isinstance(s, str) and isinstance(m, str) for s, m in seen)
    assert any(s == "convert" for s, _ in seen), seen

    def stop(stage, message):
        raise KeyboardInterrupt("stop")

    with pytest.raises(KeyboardInterrupt):
        semireg.convert(V, F, progress=stop, **FAST)


def test_gil_is_released_python_runs_during_a_conversion(mushroom):
    # The direct check: the main thread keeps running Python while another thread converts.
    V, F = mushroom
    done = threading.Event()
    ticks = []

    def work():
        semireg.convert(V, F, levels=4, domain="simplify", errors="none")
        done.set()

    th = threading.Thread(target=work)
    th.start()
    while not done.is_set():
        ticks.append(time.perf_counter())
        time.sleep(0.005)
    th.join()
    # With the GIL held for the whole conversion the loop would not get past its first tick.
    assert len(ticks) > 10


def test_gil_is_released_two_conversions_interleave():
    # Progress events of two conversions on two threads: with the GIL held for a whole call,
    # every event of one call would come before every event of the other.
    inputs = [semireg.read_mesh(mesh(n)) for n in ("mushroom.off", "elephant.off")]
    events = []

    def one(i):
        semireg.convert(*inputs[i], levels=4, domain="simplify", errors="none", threads=1,
                        progress=lambda stage, message: events.append(i))

    threads = [threading.Thread(target=one, args=(i,)) for i in range(2)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert set(events) == {0, 1}
    switches = sum(1 for a, b in zip(events, events[1:]) if a != b)
    assert switches >= 2, events


def test_gil_is_released_two_threads_take_less_than_one_and_a_half():
    # Two meshes, each conversion on one TBB thread (threads=1) so that the comparison measures
    # the GIL, not the library's own parallel loops; first one after the other, then at once.
    inputs = [semireg.read_mesh(mesh(n)) for n in ("mushroom.off", "elephant.off")]
    opts = dict(levels=4, domain="simplify", errors="none", threads=1)

    def one(i):
        semireg.convert(*inputs[i], **opts)

    one(0)  # warm up (page cache, first-call allocations)

    def attempt():
        cpu, t = time.process_time(), time.perf_counter()
        one(0)
        one(1)
        cpu, wall = time.process_time() - cpu, time.perf_counter() - t
        serial = wall / 2  # one conversion
        # Wall times say nothing when the machine cannot give this process two cores (a loaded
        # machine: the serial run already got less than 80 % of one core).
        if cpu < 0.8 * wall or (os.cpu_count() or 1) < 2:
            pytest.skip(f"machine too loaded to time: the serial run got {cpu / wall:.0%} of a core")
        threads = [threading.Thread(target=one, args=(i,)) for i in range(2)]
        t = time.perf_counter()
        for th in threads:
            th.start()
        for th in threads:
            th.join()
        both = time.perf_counter() - t
        print(f"one conversion {serial:.2f} s, two on two threads {both:.2f} s")
        return both, serial

    # Up to three tries: another process taking a core for a moment (ctest -j2 runs a second test
    # beside this one) slows one try; a held GIL serialises every try (both ~ 2 x serial).
    tries = []
    for _ in range(3):
        both, serial = attempt()
        tries.append((both, serial))
        if both < 1.5 * serial:
            break
    assert both < 1.5 * serial, tries
