"""The Python module hot against the `hot` command line (same library calls: the same numbers, bit for bit),
finite differences, DEC identities, meshio round trips, errors, the optimiser's callback and Ctrl-C.

Run by ctest (python.pytest) with PYTHONPATH=build/python, HOT_BINARY=build/hot, HOT_SOURCE_DIR=the checkout.
"""
import copy
import gc
import json
import math
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse

import hot

SOURCE = Path(os.environ.get("HOT_SOURCE_DIR", Path(__file__).resolve().parents[2]))
BINARY = os.environ.get("HOT_BINARY", str(SOURCE / "build" / "hot"))
DATA = SOURCE / "tests" / "data" / "io"


def cli(*args, check=True):
    """Runs `hot ARGS`; returns the CompletedProcess."""
    p = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"hot {' '.join(map(str, args))} exited {p.returncode}: {p.stderr}")
    return p


def cli_json(*args):
    return json.loads(cli(*args).stdout)


def cli_error(*args):
    """The message of `hot: error: MESSAGE` (exit code 1)."""
    p = cli(*args, check=False)
    assert p.returncode == 1, (p.returncode, p.stderr)
    lines = [line for line in p.stderr.splitlines() if line.startswith("hot: error: ")]
    assert len(lines) == 1, p.stderr
    return lines[0][len("hot: error: "):]


# ---- meshes -----------------------------------------------------------------------------------------


def planar_mesh(n=60, seed=1, weight_scale=2e-3):
    rng = np.random.default_rng(seed)
    pts = rng.random((n, 2))
    w = weight_scale * rng.random(n)
    return hot.regular_triangulation(pts, w).mesh


def tet_mesh(n=40, seed=2, weight_scale=2e-3):
    rng = np.random.default_rng(seed)
    pts = rng.random((n, 3))
    w = weight_scale * rng.random(n)
    return hot.regular_triangulation(pts, w).mesh


@pytest.fixture(scope="module")
def mesh_files(tmp_path_factory):
    """Meshes on disk (written by hot.write, read back by both the CLI and hot.read): a weighted planar
    mesh, a weighted tet mesh, and every valid file of tests/data/io."""
    d = tmp_path_factory.mktemp("meshes")
    files = []
    for name, mesh in (("planar", planar_mesh()), ("tets", tet_mesh())):
        path = d / f"{name}.mesh"
        hot.write(mesh, str(path))
        files.append(path)
    for name in ("square.mesh", "tets.mesh", "square.node", "tets.node", "surface.off", "surface.obj",
                 "ascii.ply", "binary_le.ply", "ascii.stl", "binary.stl"):
        files.append(DATA / name)
    return files


# ---- the CLI's numbers, to the last bit ---------------------------------------------------------------


def test_stats_equal_cli_json(mesh_files):
    for path in mesh_files:
        assert hot.stats(hot.read(str(path))) == cli_json("stats", path, "--json"), path


def test_stats_hot11_and_metrics_equal_cli_json(mesh_files):
    for path in mesh_files[:2]:
        py = hot.stats(hot.read(str(path)), hot11=True, metrics=True)
        assert py == cli_json("stats", path, "--json", "--hot11", "--metrics"), path
        assert all(v is not None for v in py["hot11"].values())


def assert_energy_equal_cli(path, kwargs, args):
    mesh = hot.read(str(path))
    value, gx, gw = hot.energy(mesh, **kwargs)
    ref = cli_json("energy", path, "--json", "--grad", *args)
    assert value == ref["energy"], (path, kwargs)
    assert np.array_equal(gx, np.array(ref["grad_positions"])), (path, kwargs)
    assert np.array_equal(gw, np.array(ref["grad_weights"])), (path, kwargs)


def test_energies_and_gradients_equal_cli_json(mesh_files):
    for path in mesh_files[:2] + [DATA / "surface.off"]:
        d = hot.read(str(path)).dim
        for kind in ("hot22", "hot11"):
            for k in range(d + 1):
                assert_energy_equal_cli(path, dict(star=k, energy=kind), ["--star", k, "--energy", kind])
        assert_energy_equal_cli(path, dict(stars={0: 1.0, d: 0.5}), ["--stars", f"0:1,{d}:0.5"])
        assert_energy_equal_cli(path, dict(star=1, density=True), ["--star", 1, "--density"])


def test_energy_agrees_with_stats():
    mesh = tet_mesh()
    s = hot.stats(mesh)
    for k in range(4):
        assert hot.energy(mesh, star=k, grad=False)[0] == s["hot22"][f"star{k}"]


def test_hidden_vertices_are_no_defect():
    import warnings

    rng = np.random.default_rng(4)
    tri = hot.regular_triangulation(rng.random((300, 2)), 3e-3 * rng.random(300))
    assert len(tri.hidden) > 0
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no "not an embedding" warning
        s = hot.stats(tri.mesh)
    assert s["overlapping"] == 0 and s["hidden_vertices"] == len(tri.hidden)
    assert np.all(np.isin(tri.hidden, tri.mesh.simplices, invert=True))


def test_improve_weights_equal_cli(tmp_path, mesh_files):
    for path in mesh_files[:2]:
        mesh = hot.read(str(path))
        out = tmp_path / (path.stem + "_w.mesh")
        cli("weights", path, "-o", out)
        r = hot.improve_weights(mesh)
        assert r.method == "exact"
        assert np.array_equal(r.mesh.weights, hot.read(str(out)).weights)
        assert np.array_equal(r.weights, r.mesh.weights)
        assert r.energy_after <= r.energy_before
        assert np.array_equal(r.mesh.points, mesh.points) and np.array_equal(r.mesh.simplices, mesh.simplices)
        out1 = tmp_path / (path.stem + "_w1.mesh")
        cli("weights", path, "-o", out1, "--star", 1, "--keep-regular")
        r1 = hot.improve_weights(mesh, star=1, keep_regular=True)
        assert r1.method == "lbfgs+keep-regular"
        assert np.array_equal(r1.mesh.weights, hot.read(str(out1)).weights)


def test_improve_weights_warns_when_keep_regular_is_forced():
    with pytest.warns(UserWarning, match="unbounded below"):
        r = hot.improve_weights(planar_mesh(), star=0, method="lbfgs")
    assert r.keep_regular_forced


def test_optimize_equals_cli(tmp_path):
    out = tmp_path / "disk.mesh"
    cli("optimize", "--domain", "disk", "--vertices", 120, "--seed", 3, "--iterations", 5, "-o", out, "-q")
    r = hot.optimize("disk", vertices=120, seed=3, iterations=5)
    ref = hot.read(str(out))
    assert np.array_equal(r.mesh.points, ref.points)
    assert np.array_equal(r.mesh.weights, ref.weights)
    assert np.array_equal(r.mesh.simplices, ref.simplices)
    assert r.stop == "iteration limit" and len(r.history) > 0


# ---- gradients against finite differences ----------------------------------------------------------


@pytest.mark.parametrize("make, kind", [(planar_mesh, "hot22"), (tet_mesh, "hot22"), (planar_mesh, "hot11"),
                                        (tet_mesh, "hot11")])
def test_gradients_match_finite_differences(make, kind):
    mesh = make(n=25)
    rng = np.random.default_rng(5)
    scale = np.ptp(mesh.points)
    for k in range(mesh.dim + 1):
        _, gx, gw = hot.energy(mesh, star=k, energy=kind)
        for _ in range(4):
            i, c = int(rng.integers(mesh.num_vertices)), int(rng.integers(mesh.ambient_dim))
            h = 1e-6 * scale
            m = mesh.copy()
            m.points[i, c] += h
            ep = hot.energy(m, star=k, energy=kind, grad=False)[0]
            m.points[i, c] -= 2 * h
            em = hot.energy(m, star=k, energy=kind, grad=False)[0]
            fd = (ep - em) / (2 * h)
            assert abs(fd - gx[i, c]) <= 1e-5 * np.abs(gx).max(), (k, i, c, fd, gx[i, c])
            hw = 1e-6 * scale**2
            m = mesh.copy()
            m.weights[i] += hw
            ep = hot.energy(m, star=k, energy=kind, grad=False)[0]
            m.weights[i] -= 2 * hw
            em = hot.energy(m, star=k, energy=kind, grad=False)[0]
            fd = (ep - em) / (2 * hw)
            assert abs(fd - gw[i]) <= 1e-5 * np.abs(gw).max(), (k, i, fd, gw[i])


def test_density_gradient_is_the_quotient_rule():
    mesh = planar_mesh()
    e, gx, gw = hot.energy(mesh, star=2)
    q, qx, qw = hot.energy(mesh, star=2, density=True)
    volume = hot.stats(mesh)["volume"]
    assert q == pytest.approx(e / volume, rel=1e-14)
    assert np.allclose(qw, gw / volume, rtol=1e-12, atol=0)


# ---- DEC: scipy matrices ----------------------------------------------------------------------------


@pytest.mark.parametrize("make", [planar_mesh, tet_mesh])
def test_exterior_derivatives_compose_to_zero(make):
    mesh = make()
    ds = [hot.d(mesh, k) for k in range(mesh.dim)]
    for k, dk in enumerate(ds):
        assert isinstance(dk, scipy.sparse.csr_matrix)
        assert dk.shape == (len(hot.cells(mesh, k + 1)), len(hot.cells(mesh, k)))
        assert set(np.unique(dk.data)) <= {-1.0, 1.0}
    for k in range(mesh.dim - 1):
        product = ds[k + 1] @ ds[k]
        assert product.shape == (ds[k + 1].shape[0], ds[k].shape[1])
        assert np.count_nonzero(product.toarray()) == 0


@pytest.mark.parametrize("make", [planar_mesh, tet_mesh])
def test_hodge_stars_sum_to_binomial_volume(make):
    mesh = make()
    volume = hot.stats(mesh)["volume"]
    d = mesh.dim
    for k in range(d + 1):
        star = hot.hodge_star(mesh, k)
        assert isinstance(star, scipy.sparse.csr_matrix)
        primal = hot.primal_volumes(mesh, k)
        dual = hot.dual_volumes(mesh, k)
        assert star.shape == (len(primal), len(primal))
        assert np.allclose(star.diagonal(), dual / primal, rtol=1e-14, atol=0)
        # sum over k-simplices of |sigma| |*sigma| = C(d, k) |M|
        total = np.sum(star.diagonal() * primal * primal)
        assert total == pytest.approx(math.comb(d, k) * volume, rel=1e-12), k


@pytest.mark.parametrize("make", [planar_mesh, tet_mesh])
def test_laplacians(make):
    mesh = make()
    d0, star1 = hot.d(mesh, 0), hot.hodge_star(mesh, 1)
    L = hot.primal_laplacian(mesh)
    assert isinstance(L, scipy.sparse.csr_matrix)
    ref = (d0.T @ star1 @ d0).toarray()
    assert np.allclose(L.toarray(), ref, rtol=0, atol=1e-12 * np.abs(ref).max())
    assert np.allclose(np.asarray(L.sum(axis=1)).ravel(), 0, atol=1e-12 * np.abs(ref).max())
    S = hot.dual_laplacian(mesh)
    assert S.shape == (mesh.num_simplices, mesh.num_simplices)
    assert np.allclose(S.toarray(), S.toarray().T, rtol=0, atol=1e-12 * abs(S).max())


def test_weighted_circumcenters_have_equal_power():
    for mesh in (planar_mesh(), tet_mesh()):
        for k in range(1, mesh.dim + 1):
            c = hot.weighted_circumcenters(mesh, k)
            cells = hot.cells(mesh, k)
            assert c.shape == (len(cells), mesh.ambient_dim)
            x, w = mesh.points[cells], mesh.weights[cells]
            power = np.sum((x - c[:, None, :]) ** 2, axis=2) - w
            assert np.allclose(power, power[:, :1], rtol=1e-9, atol=1e-12)  # slivers: far centres
        assert np.array_equal(hot.weighted_circumcenters(mesh), hot.weighted_circumcenters(mesh, mesh.dim))
        assert np.array_equal(hot.weighted_circumcenters(mesh, 0), mesh.points)


# ---- Mesh: numpy views, files, meshio -------------------------------------------------------------


def test_mesh_properties_are_views():
    mesh = planar_mesh()
    p, w, s = mesh.points, mesh.weights, mesh.simplices
    assert p.dtype == np.float64 and p.shape == (mesh.num_vertices, 2)
    assert s.dtype == np.int32 and s.shape == (mesh.num_simplices, 3)
    assert np.shares_memory(p, mesh.points) and np.shares_memory(w, mesh.weights)
    assert np.shares_memory(s, mesh.simplices)
    p[0, 0] += 0.25
    w[1] = 0.5
    assert mesh.points[0, 0] == p[0, 0] and mesh.weights[1] == 0.5
    before = hot.energy(mesh, star=2, grad=False)[0]
    mesh.weights = np.zeros(mesh.num_vertices)
    assert hot.energy(mesh, star=2, grad=False)[0] != before
    c = copy.deepcopy(mesh)
    assert not np.shares_memory(c.points, mesh.points) and np.array_equal(c.points, mesh.points)
    view = hot.Mesh(np.eye(3)[:, :2], [[0, 1, 2]]).points  # the view keeps its mesh alive
    gc.collect()
    assert np.array_equal(view, np.eye(3)[:, :2])


def test_mesh_pickles():
    import pickle

    mesh = tet_mesh()
    back = pickle.loads(pickle.dumps(mesh))
    assert type(back) is hot.Mesh and repr(back) == repr(mesh)
    for name in ("points", "simplices", "weights"):
        assert np.array_equal(getattr(back, name), getattr(mesh, name))
    assert hot.Mesh.__module__ == "hot" and hot.InputError.__module__ == "hot"


def test_mesh_from_arrays():
    m = hot.Mesh([[0, 0], [1, 0], [0, 1]], np.array([[0, 1, 2]], dtype=np.int64), [0.0, 0.1, 0.2])
    assert (m.dim, m.ambient_dim, m.num_vertices, m.num_simplices) == (2, 2, 3, 1)
    assert not m.is_surface and "3 vertices" in repr(m)
    s = hot.Mesh(np.eye(3), [[0, 1, 2]])
    assert s.is_surface and s.dim == 2 and s.ambient_dim == 3


@pytest.mark.parametrize("ext", [".mesh", ".off", ".node"])
def test_write_read_round_trip(tmp_path, ext):
    for mesh in (planar_mesh(), tet_mesh()) if ext != ".off" else (planar_mesh(),):
        path = tmp_path / f"m{mesh.dim}{ext}"
        hot.write(mesh, str(path))
        back = hot.read(str(path))
        assert np.array_equal(back.points, mesh.points)
        assert np.array_equal(back.simplices, mesh.simplices)
        assert np.array_equal(back.weights, mesh.weights)


def test_write_vtu_carries_weights_and_quality_fields(tmp_path):
    import meshio

    mesh = planar_mesh()
    path = tmp_path / "m.vtu"
    hot.write(mesh, str(path))
    m = meshio.read(str(path))
    assert np.array_equal(m.point_data["weight"], mesh.weights)
    assert "min_barycentric" in m.cell_data
    hot.write(mesh, str(tmp_path / "f.vtu"), fields={"id": np.arange(mesh.num_simplices, dtype=float)})
    assert np.array_equal(meshio.read(str(tmp_path / "f.vtu")).cell_data["id"][0], np.arange(mesh.num_simplices))


@pytest.mark.parametrize("ext", [".vtu", ".vtk", ".msh"])
def test_meshio_round_trip_keeps_weights(tmp_path, ext):
    import meshio

    for mesh in (planar_mesh(), tet_mesh()):
        m = hot.to_meshio(mesh)
        assert np.array_equal(m.point_data["weight"], mesh.weights)
        path = tmp_path / f"m{mesh.dim}{ext}"
        meshio.write(str(path), m, **({"file_format": "gmsh", "binary": False} if ext == ".msh" else {}))
        back = hot.from_meshio(meshio.read(str(path)))
        assert (back.dim, back.ambient_dim) == (mesh.dim, mesh.ambient_dim)
        assert np.array_equal(back.points, mesh.points)
        assert np.array_equal(back.simplices, mesh.simplices)
        assert np.array_equal(back.weights, mesh.weights)
        assert hot.stats(back) == hot.stats(mesh)


def test_from_meshio_without_weights_or_cells():
    import meshio

    m = meshio.Mesh(np.eye(3), [("triangle", np.array([[0, 1, 2]]))])
    mesh = hot.from_meshio(m)
    assert mesh.is_surface and np.array_equal(mesh.weights, np.zeros(3))
    with pytest.raises(hot.Error, match="no triangle or tetra cells"):
        hot.from_meshio(meshio.Mesh(np.eye(3), [("line", np.array([[0, 1]]))]))


# ---- errors: ValueError with the CLI's message ------------------------------------------------------


BAD_FILES = {
    "token.off": "OFF\n3 1 0\n0 0 0\n1 0 x\n0 1 0\n3 0 1 2\n",
    "index.off": "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n",
    "truncated.mesh": "MeshVersionFormatted 2\nDimension 2\nVertices\n3\n0 0 1\n1 0 1\n",
    "unknown.xyz": "1 2 3\n",
}


def test_bad_files_raise_value_error_with_the_cli_message(tmp_path):
    for name, content in BAD_FILES.items():
        path = tmp_path / name
        path.write_text(content)
        message = cli_error("stats", path)
        with pytest.raises(ValueError) as e:
            hot.read(str(path))
        assert isinstance(e.value, hot.InputError)
        assert str(e.value) == message, name
    missing = tmp_path / "missing.mesh"
    with pytest.raises(hot.InputError) as e:
        hot.read(str(missing))
    assert str(e.value) == cli_error("stats", missing)


def test_degenerate_mesh_raises_the_cli_message(tmp_path):
    path = tmp_path / "flat.off"
    path.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n")
    message = cli_error("stats", path)
    assert message.startswith(f"{path}: ")
    with pytest.raises(hot.GeometryError) as e:
        hot.stats(hot.read(str(path)))  # read does not validate; stats does, as `hot stats` does
    assert str(e.value) == "mesh: " + message[len(f"{path}: "):]
    with pytest.raises(ValueError) as e2:
        hot.Mesh([[0, 0], [1, 0], [2, 0]], [[0, 1, 2]])
    assert str(e2.value) == str(e.value)


def test_bad_stars_raise_the_cli_message(mesh_files):
    path = mesh_files[0]
    mesh = hot.read(str(path))
    for args, kwargs in ((["--stars", "5:1"], dict(stars={5: 1})), (["--stars", "1:-1"], dict(stars={1: -1})),
                         (["--stars", "0:0"], dict(stars={0: 0})), (["--star", 3], dict(star=3))):
        message = cli_error("energy", path, *args)
        with pytest.raises(ValueError) as e:
            hot.energy(mesh, **kwargs)
        assert str(e.value) == message, (args, str(e.value), message)


def test_bad_arrays_raise_value_error():
    with pytest.raises(ValueError, match=r"points: expected shape \(n, 2\) or \(n, 3\)"):
        hot.Mesh(np.zeros((3, 4)), [[0, 1, 2]])
    with pytest.raises(ValueError, match="simplices: expected an integer array"):
        hot.Mesh(np.eye(3)[:, :2], [[0.0, 1.0, 2.0]])
    with pytest.raises(hot.GeometryError, match=r"mesh: simplex 0 refers to vertex 3, outside 0\.\.2"):
        hot.Mesh(np.eye(3)[:, :2], [[0, 1, 3]])
    with pytest.raises(hot.GeometryError, match="refers to vertex -1"):
        hot.Mesh(np.eye(3)[:, :2], [[0, 1, -1]])
    with pytest.raises(ValueError, match=r"weights: expected shape \(3,\)"):
        hot.Mesh(np.eye(3)[:, :2], [[0, 1, 2]], weights=[1.0])
    with pytest.raises(hot.GeometryError):
        hot.regular_triangulation(np.zeros((5, 2)))
    with pytest.raises(ValueError, match="unknown HOT energy 'hot33'"):
        hot.energy(planar_mesh(), energy="hot33")
    with pytest.raises(ValueError, match="outside 0..2"):
        hot.hodge_star(planar_mesh(), 3)


# ---- optimize: callback, Ctrl-C, domains -------------------------------------------------------------


def test_callback_returning_false_stops_with_the_best_mesh():
    calls = []

    def callback(it):
        calls.append(it)
        return len(calls) < 3

    r = hot.optimize("disk", vertices=150, seed=2, callback=callback)
    keys = {"phase", "iteration", "phase_iteration", "energy", "measure", "value", "threshold"}
    assert len(calls) == 3 and keys <= set(calls[0])
    assert r.stop == "interrupted"
    assert r.mesh.num_simplices > 0
    s = hot.stats(r.mesh)
    assert s["vertices"] == 150 and s["simplices"] == r.mesh.num_simplices
    full = hot.optimize("disk", vertices=150, seed=2)
    assert full.stop == "converged" and len(full.history) > len(r.history)


def test_callback_exception_propagates_with_the_result():
    def callback(it):
        raise RuntimeError("from the callback")

    with pytest.raises(RuntimeError, match="from the callback") as e:
        hot.optimize("disk", vertices=100, callback=callback)
    assert isinstance(e.value.result, hot.OptimizeResult) and e.value.result.stop == "interrupted"


def test_ctrl_c_raises_keyboard_interrupt_with_the_best_result():
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    t0 = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt) as e:
            hot.optimize("disk", vertices=6000, seed=1)
    finally:
        timer.cancel()
    result = e.value.result
    assert isinstance(result, hot.OptimizeResult) and result.stop == "interrupted"
    assert result.mesh.num_simplices > 0
    assert time.monotonic() - t0 < 60


def test_ctrl_c_stops_improve_weights_with_the_best_weights_so_far():
    mesh = hot.regular_triangulation(np.random.default_rng(3).random((20000, 3)), np.zeros(20000)).mesh
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    t0 = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt) as e:
            hot.improve_weights(mesh, star=1, keep_regular=True)
    finally:
        timer.cancel()
    result = e.value.result
    assert result.stopped and len(result.weights) == mesh.num_vertices
    assert np.all(np.isfinite(result.weights))
    assert time.monotonic() - t0 < 60


def test_gil_is_released_during_long_calls():
    count = [0]
    done = threading.Event()

    def spin():
        while not done.is_set():
            count[0] += 1

    thread = threading.Thread(target=spin)
    points = np.random.default_rng(0).random((30000, 3))
    thread.start()
    try:
        time.sleep(0.05)
        before = count[0]
        t0 = time.monotonic()
        hot.regular_triangulation(points)
        elapsed = time.monotonic() - t0
        during = count[0] - before
    finally:
        done.set()
        thread.join()
    assert elapsed > 0.05 and during > 1000, (elapsed, during)


def test_optimize_domains(tmp_path):
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    r = hot.optimize(square, vertices=80, iterations=3, init_iterations=3)
    assert r.mesh.dim == 2 and abs(hot.stats(r.mesh)["volume"] - 1.0) < 0.05
    hole = 0.25 + 0.5 * square[::-1]
    r = hot.optimize([square, hole], vertices=100, iterations=3, init_iterations=3)
    assert abs(hot.stats(r.mesh)["volume"] - 0.75) < 0.1
    r = hot.optimize(str(SOURCE / "tests" / "data" / "domains" / "l_shape.xy"), vertices=80, iterations=2)
    assert r.mesh.num_simplices > 0
    ball = hot.optimize("ball", vertices=200, iterations=2, init_iterations=2)
    surface = hot.read(str(DATA / "surface.off"))
    if surface.is_surface:
        try:
            r = hot.optimize(surface, vertices=60, iterations=2, init_iterations=2)
        except hot.GeometryError as e:  # tests/data/io/surface.off need not be closed
            assert "mesh:" in str(e)
        else:
            assert r.mesh.dim == 3
    assert ball.mesh.dim == 3 and ball.mesh.num_simplices > 0
    r = hot.optimize("square", points=np.random.default_rng(1).random((200, 2)), iterations=2, init_iterations=2)
    assert r.mesh.num_vertices == 200
    with pytest.raises(ValueError):
        hot.optimize("nowhere")



def test_optimize_exudes_slivers_in_3d_and_exude_0_turns_it_off():
    on = hot.optimize("ball", vertices=400)
    off = hot.optimize("ball", vertices=400, exude=0)
    e = on.exudation
    assert off.exudation["slivers_before"] == 0 and off.exudation["vertices_reweighted"] == 0
    assert e["min_dihedral_after"] >= e["min_dihedral_before"]
    assert e["slivers_after"] <= e["slivers_before"]
    assert hot.stats(on.mesh)["outcentered"] <= hot.stats(off.mesh)["outcentered"]
    with pytest.raises(ValueError):
        hot.optimize("ball", vertices=100, exude=-1)

def test_optimize_graded_and_features():
    # a sizing field: the count from the field, finer edges where h is small
    r = hot.optimize("disk", size="0.05 + 0.1*min(1, sqrt((x-0.5)^2+y^2))")
    n = r.mesh.num_vertices
    assert 150 < n < 1500
    p, t = np.asarray(r.mesh.points), np.asarray(r.mesh.simplices)
    e = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
    mid = 0.5 * (p[e[:, 0]] + p[e[:, 1]])
    length = np.linalg.norm(p[e[:, 0]] - p[e[:, 1]], axis=1)
    near = np.linalg.norm(mid - [0.5, 0], axis=1) < 0.2
    far = np.linalg.norm(mid - [0.5, 0], axis=1) > 1.0
    assert np.median(length[far]) > 2 * np.median(length[near])
    assert hot.optimize("square", size=0.2, iterations=1, init_iterations=1).mesh.num_vertices > 100
    assert hot.optimize("disk", vertices=300, size="0.05 + 0.1*x^2", iterations=1, init_iterations=1).mesh.num_vertices == 300
    # to convergence the refinement may add vertices (counted); refine=False keeps exactly `vertices`
    r = hot.optimize("disk", vertices=300, size="0.05 + 0.1*x^2")
    assert r.mesh.num_vertices == 300 + r.refined_vertices
    assert hot.optimize("disk", vertices=300, size="0.05 + 0.1*x^2", refine=False).refined_vertices == 0
    assert r.refine_rounds >= 0 and r.refine_rejected in (0, 1)
    with pytest.raises(hot.Error):
        hot.optimize("disk", size="0.1 +* x")
    # features: the box keeps its corners and edges, no vertex hidden
    b = hot.optimize("box", vertices=300)
    used = np.unique(np.asarray(b.mesh.simplices))
    assert len(used) == b.mesh.num_vertices == 300 + b.refined_vertices
    x = np.asarray(b.mesh.points)
    for corner in [[-1, -1, -1], [1, 1, 1]]:
        assert np.min(np.linalg.norm(x - corner, axis=1)) < 1e-12
    with pytest.raises(ValueError):
        hot.optimize("box", feature_angle=200)
    with pytest.raises(ValueError):
        hot.optimize("box", feature_fit="tight")
    assert hot.optimize("box", vertices=150, iterations=1, init_iterations=1, feature_fit="exact").mesh.num_vertices >= 150
    # 2D constraints inside a .poly domain: the interface's kink (2, 2.5) is a vertex, fixed
    poly = os.path.join(os.environ["HOT_SOURCE_DIR"], "tests", "data", "domains", "interface.poly")
    c = hot.optimize(poly, vertices=400)
    x = np.asarray(c.mesh.points)
    assert np.min(np.linalg.norm(x - [2, 2.5], axis=1)) < 1e-12
    f = hot.measure_features(poly, c.mesh)
    assert f["curves"] == 8 and f["corners_kept"] == f["corners"] == 16
    assert f["missing_chain_edges"] == 0 and f["missing"] == []
    assert f["hausdorff_relative"] <= 1e-6
    s = hot.measure_sizing(r.mesh, "0.05 + 0.1*x^2")
    assert len(s["bands"]) == 5 and 0.5 < s["median_length_over_size"] < 2
    assert s["max_length_over_size"] >= s["median_length_over_size"]
    assert 0 <= s["worst_band_deviation"] < 1


def test_optimize_surface_domain_from_a_tet_mesh():
    # the volume a tetrahedral mesh fills: the box as 6 tetrahedra
    box = hot.optimize("box", vertices=150, iterations=1, init_iterations=1).mesh
    r = hot.optimize(box, vertices=120, iterations=1, init_iterations=1)
    assert r.mesh.dim == 3 and r.mesh.num_simplices > 0


# ---- the Python examples ---------------------------------------------------------------------------


@pytest.mark.parametrize("example", ["triangulate_stats", "mesh_weights", "optimize_disk"])
def test_python_examples_run(example):
    script = SOURCE / "examples" / "python" / f"{example}.py"
    p = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip()


def test_threads_limit_and_environment():
    hot.set_threads(1)
    assert hot.threads() == 1
    hot.set_threads(0)
    assert hot.threads() >= 1
    with pytest.raises(ValueError):
        hot.set_threads(-1)
    code = "import hot; print(hot.threads())"
    env = dict(os.environ, HOT_THREADS="1")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "1"
    env["HOT_THREADS"] = "many"
    bad = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert bad.returncode != 0 and "HOT_THREADS" in bad.stderr


def test_readme_callback_snippet_stops_at_step_50():
    # the README's line, as printed there: the count is global, so the run stops after 50 steps
    readme = (Path(os.environ.get("HOT_SOURCE_DIR", Path(__file__).parents[2])) / "README.md").read_text()
    line = next(l for l in readme.splitlines() if l.startswith("result = hot.optimize(") and "callback" in l)
    scope = {"hot": hot}
    exec(line.split("  #")[0], scope)
    result = scope["result"]
    assert result.stop == "interrupted"
    assert len(result.history) == 50
    assert [h["iteration"] for h in result.history] == list(range(1, 51))


def _box_surface():
    pts = np.array([[x, y, z] for z in (0.0, 1.0) for y in (0.0, 1.0) for x in (0.0, 2.0)])
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    tris = [t for q in quads for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))]
    return hot.Mesh(pts, np.array(tris))


def test_refs_and_boundary_faces_are_exposed_written_and_read_back(tmp_path):
    r = hot.optimize(_box_surface(), vertices=300, seed=1)
    m = r.mesh
    assert m.boundary_faces.shape[1] == 3 and len(m.boundary_faces) > 0
    assert len(m.boundary_refs) == len(m.boundary_faces)
    assert len(set(m.boundary_refs.tolist())) == 6  # one ref per face of the box
    assert len(m.simplex_refs) == m.num_simplices and set(m.simplex_refs.tolist()) == {1}
    # the views are the mesh's memory, the setters check sizes
    with pytest.raises(ValueError):
        m.boundary_refs = np.zeros(3, dtype=np.int32)
    for ext in ("mesh", "msh"):  # the formats that carry boundary faces (io.hpp)
        path = str(tmp_path / f"box.{ext}")
        hot.write(m, path)
        back = hot.read(path)
        assert np.array_equal(back.simplex_refs, m.simplex_refs), ext
        key = lambda f, r: sorted(zip(map(tuple, np.sort(f, axis=1).tolist()), r.tolist()))
        assert key(back.boundary_faces, back.boundary_refs) == key(m.boundary_faces, m.boundary_refs), ext
    # meshio and pickle carry them
    via = hot.from_meshio(hot.to_meshio(m))
    assert np.array_equal(via.simplex_refs, m.simplex_refs)
    assert np.array_equal(via.boundary_faces, m.boundary_faces) and np.array_equal(via.boundary_refs, m.boundary_refs)
    import pickle
    again = pickle.loads(pickle.dumps(m))
    assert np.array_equal(again.boundary_refs, m.boundary_refs) and np.array_equal(again.simplex_refs, m.simplex_refs)
    # removing them
    m.boundary_refs = None
    assert len(m.boundary_refs) == 0


def test_write_dual_and_write_mpas_write_what_hot_dual_writes(tmp_path):
    mesh = hot.optimize("disk", vertices=150, seed=3).mesh
    hot.write(mesh, str(tmp_path / "d.mesh"))
    cli = subprocess.run([os.environ["HOT_BINARY"], "dual", str(tmp_path / "d.mesh"), "-o", str(tmp_path / "cli"),
                          "-q"], capture_output=True, text=True)
    assert cli.returncode == 0, cli.stderr
    s = hot.write_dual(mesh, str(tmp_path / "py"))
    assert s["mpas_skipped"] in ("", "hot was built without netCDF (libnetcdf-dev)")
    assert len(s["files"]) > 5 and len(s["negative_dual_volumes"]) == 2
    for f in s["files"]:
        twin = tmp_path / Path(f).name.replace("py.", "cli.", 1)
        if f.endswith(".json"):
            continue  # names its input
        assert Path(f).read_bytes() == twin.read_bytes(), f
    only = hot.write_dual(mesh, str(tmp_path / "only"), only=["json", "mtx"])
    assert all(f.endswith((".json", ".mtx")) for f in only["files"])
    with pytest.raises(ValueError, match="unknown part"):
        hot.write_dual(mesh, str(tmp_path / "bad"), only=["cells"])
    if not s["mpas_skipped"]:
        hot.write_mpas(mesh, str(tmp_path / "grid.nc"))
        assert (tmp_path / "grid.nc").read_bytes() == (tmp_path / "py.mpas.nc").read_bytes()
        # the closed form (every vertex a cell), as hot dual --mpas-boundary closed writes it
        hot.write_mpas(mesh, str(tmp_path / "closed.nc"), boundary="closed")
        subprocess.run([os.environ["HOT_BINARY"], "dual", str(tmp_path / "d.mesh"), "-o", str(tmp_path / "cc"), "-q",
                        "--only", "mpas", "--mpas-boundary", "closed"], check=True)
        assert (tmp_path / "closed.nc").read_bytes() == (tmp_path / "cc.mpas.nc").read_bytes()
        assert (tmp_path / "closed.nc").read_bytes() != (tmp_path / "grid.nc").read_bytes()
        with pytest.raises(ValueError, match="culled or closed"):
            hot.write_mpas(mesh, str(tmp_path / "open.nc"), boundary="open")
        ball = hot.optimize("ball", vertices=100, seed=1, iterations=1, init_iterations=1).mesh
        with pytest.raises(ValueError, match="planar"):
            hot.write_mpas(ball, str(tmp_path / "ball.nc"))


def test_geometry_keeps_the_complex_and_gives_the_module_functions_results():
    for mesh in (hot.optimize("disk", vertices=200, seed=2).mesh,
                 hot.regular_triangulation(np.random.default_rng(4).random((300, 3)), np.zeros(300)).mesh):
        g = hot.Geometry(mesh)
        for k in range(mesh.dim + 1):
            assert np.array_equal(g.cells(k), hot.cells(mesh, k))
            assert np.array_equal(g.primal_volumes(k), hot.primal_volumes(mesh, k))
            assert np.array_equal(g.dual_volumes(k), hot.dual_volumes(mesh, k))
            assert (g.hodge_star(k) != hot.hodge_star(mesh, k)).nnz == 0
        for k in range(mesh.dim):
            assert (g.d(k) != hot.d(mesh, k)).nnz == 0
        assert (g.primal_laplacian() != hot.primal_laplacian(mesh)).nnz == 0
        assert (g.dual_laplacian() != hot.dual_laplacian(mesh)).nnz == 0
        assert g.builds == (1, 1)  # every call above from one complex and one primal-dual build
        with pytest.raises(ValueError):
            g.hodge_star(mesh.dim + 1)


def test_dual_cells_as_arrays_have_the_dual_volumes():
    # 2D: the shoelace area of every vertex's polygon is its dual_volume (*0's numerator); the dual segment of
    # every edge has the signed dual length (independent of the flag sums the library uses)
    mesh = hot.optimize("disk", vertices=200, seed=5).mesh
    c = hot.dual(mesh)
    pts, off, cp = c["points"], c["cell_offsets"], c["cell_points"]
    area = []
    for v in range(mesh.num_vertices):
        poly = pts[cp[off[v]:off[v + 1]]]
        x, y = poly[:, 0], poly[:, 1]
        area.append(0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
    assert np.allclose(area, hot.dual_volumes(mesh, 0), rtol=1e-10, atol=1e-14)
    seg = pts[c["segments"]]
    edges = hot.cells(mesh, 1)
    p = mesh.points
    t = p[edges[:, 1]] - p[edges[:, 0]]
    jt = np.stack([-t[:, 1], t[:, 0]], axis=1) / np.linalg.norm(t, axis=1)[:, None]
    signed = np.sum((seg[:, 1] - seg[:, 0]) * jt, axis=1)
    assert np.allclose(signed, hot.dual_volumes(mesh, 1), rtol=1e-9, atol=1e-13)
    assert c["point_simplex"].shape == (len(pts), 2)
    # 3D: polyhedra in face-stream layout, one per vertex, as many polygons as edges
    ball = hot.optimize("ball", vertices=150, seed=1, iterations=2, init_iterations=2).mesh
    c3 = hot.dual(ball)
    assert len(c3["cell_offsets"]) == ball.num_vertices + 1
    assert len(c3["polygon_offsets"]) == len(hot.cells(ball, 1)) + 1


def test_messages_use_the_python_names():
    # library messages name the argument, not a command-line flag, and a polygon's vertices by their row (from 0)
    mesh = hot.optimize("disk", vertices=100, seed=1).mesh
    with pytest.raises(ValueError, match=r"^star 5: no such star in dimension 2"):
        hot.energy(mesh, star=5)
    with pytest.raises(hot.GeometryError, match=r"from vertex 0 \(0, 0\) to vertex 1 \(1, 1\)"):
        hot.optimize(np.array([[0, 0], [1, 1], [1, 0], [0, 1.0]]), vertices=50)
