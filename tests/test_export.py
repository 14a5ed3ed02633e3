"""The exported code is the model: NumPy and C (compiled by gcc here) equal ``dynamics`` to 1e-12 on
10⁴ random states for each of 10 parameter sets with friction; the URDF reads back into the same
parameters; the sheet is one A4 page whose numbers are the model's; bad input is refused in words."""

from __future__ import annotations

import contextlib
import ctypes
import importlib.util
import io
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from dynamics import Params, breakdown, idm, inertia_matrix, regressor
from dynamics.export import formats, from_urdf
from dynamics.export.cli import main
from dynamics.export.model import Exportable
from dynamics.export.sheet import SIGNIFICANT

STATES, SETS = 10_000, 10
RTOL = 1e-12
ROOT = Path(__file__).resolve().parents[1]


def random_params(rng: np.random.Generator) -> Params:
    """A physical arm: every parameter scaled by 0.5-2 from the defaults (zz_j kept above mx_j²/m_j)."""
    d = Params().as_dict()
    v = {n: x * rng.uniform(0.5, 2.0) for n, x in d.items()}
    for j in (1, 2):
        v[f"zz{j}"] = max(v[f"zz{j}"], 1.2 * v[f"mx{j}"] ** 2 / v[f"m{j}"])
    return Params(**v)


@pytest.fixture(scope="module")
def sets() -> list[Params]:
    rng = np.random.default_rng(25)
    return [random_params(rng) for _ in range(SETS)]


@pytest.fixture(scope="module")
def states() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(2025)
    return (
        rng.uniform(-np.pi, np.pi, (STATES, 2)),
        rng.uniform(-3, 3, (STATES, 2)),
        rng.uniform(-8, 8, (STATES, 2)),
    )


def expected(q, qd, qdd, p: Params) -> dict[str, np.ndarray]:
    """What ``dynamics`` says, by name of the exported function, flattened row-major per state."""
    parts = breakdown(q, qd, qdd, p)
    n = len(q)
    return {
        "idm": idm(q, qd, qdd, p),
        "H": inertia_matrix(q, p).reshape(n, 4),
        "coriolis": parts["coriolis"],
        "G": parts["gravity"],
        "friction": parts["friction"],
        "W": regressor(q, qd, qdd, p, "vertical_friction").reshape(n, 22),
    }


def assert_close(got: np.ndarray, want: np.ndarray, what: str) -> None:
    """Relative to the size of each output over the states (a torque that crosses zero is no test of
    relative error at its zero): max |got - want| <= RTOL * max |want|, column by column."""
    scale = np.maximum(np.abs(want).max(axis=0), 1e-300)
    err = (np.abs(got - want).max(axis=0) / scale).max()
    assert err <= RTOL, f"{what}: relative error {err:.3g} > {RTOL:g}"


def _numpy_module(path: Path, name: str):
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_numpy_export_is_the_model(sets, states, tmp_path):
    q, qd, qdd = states
    for k, p in enumerate(sets):
        paths = formats.write(Exportable.from_params(p), "numpy", tmp_path / f"set{k}")
        module = _numpy_module(paths[0], f"idm2r_model_{k}")
        imports = [x for x in paths[0].read_text().splitlines() if x.startswith(("import ", "from "))]
        assert imports == ["import numpy"], imports
        inputs = {"q": q, "qd": qd, "qdd": qdd}
        for name, want in expected(q, qd, qdd, p).items():
            f = getattr(module, name)
            args = [inputs[a] for a in f.__code__.co_varnames[: f.__code__.co_argcount]]
            assert_close(np.asarray(f(*args)).reshape(len(q), -1), want, f"numpy {name}, set {k}")
        # Any leading shape: one state, and a (2, 5000) grid of states.
        assert module.idm(q[0], qd[0], qdd[0]).shape == (2,)
        assert module.W(q.reshape(2, -1, 2), qd.reshape(2, -1, 2), qdd.reshape(2, -1, 2)).shape == (
            2,
            5000,
            2,
            11,
        )
        assert np.allclose(module.W(q, qd, qdd) @ module.K, module.idm(q, qd, qdd), rtol=1e-12, atol=1e-12)


_DRIVER = """
#define BATCH(NAME, FN, N_OUT) \\
void NAME(int n, const double *q, const double *qd, const double *qdd, double *out) \\
{ for (int i = 0; i < n; ++i) FN; }
"""
_CALLS = {
    "idm": "idm2r_idm(q + 2*i, qd + 2*i, qdd + 2*i, out + 2*i)",
    "H": "idm2r_H(q + 2*i, out + 4*i)",
    "coriolis": "idm2r_coriolis(q + 2*i, qd + 2*i, out + 2*i)",
    "G": "idm2r_G(q + 2*i, out + 2*i)",
    "friction": "idm2r_friction(qd + 2*i, out + 2*i)",
    "W": "idm2r_W(q + 2*i, qd + 2*i, qdd + 2*i, out + 22*i)",
}
_WIDTH = {"idm": 2, "H": 4, "coriolis": 2, "G": 2, "friction": 2, "W": 22}


@pytest.mark.skipif(shutil.which("gcc") is None, reason="needs gcc")
def test_c_export_compiles_and_is_the_model(sets, states, tmp_path):
    """Each set's idm2r.c compiles alone with -std=c99 -Wall -Werror (-pedantic too); then all ten, each
    renamed by the preprocessor, and a batch loop over the states go into one library (one compile)."""
    units = []
    for k, p in enumerate(sets):
        formats.write(Exportable.from_params(p), "c", tmp_path / f"set{k}")
        renames = "".join(f"#define idm2r_{n} set{k}_{n}\n" for n in (*_CALLS, "K"))
        batches = "".join(f"BATCH(batch{k}_{n}, {_CALLS[n]}, {_WIDTH[n]})\n" for n in _CALLS)
        undef = "".join(f"#undef idm2r_{n}\n" for n in (*_CALLS, "K"))
        units.append(f'{renames}#undef IDM2R_H\n#include "set{k}/idm2r.c"\n{batches}{undef}')
    alone = ["gcc", "-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-fsyntax-only"]
    result = subprocess.run([*alone, str(tmp_path / "set0" / "idm2r.c")], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    (tmp_path / "all.c").write_text(_DRIVER + "\n".join(units))
    lib = tmp_path / "libidm2r.so"
    cmd = [
        "gcc",
        "-std=c99",
        "-Wall",
        "-Werror",
        "-O2",
        "-shared",
        "-fPIC",
        "-o",
        str(lib),
        str(tmp_path / "all.c"),
        "-lm",
    ]
    result = subprocess.run(cmd, capture_output=True, text=True, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    c = ctypes.CDLL(str(lib))
    q, qd, qdd = (np.ascontiguousarray(a) for a in states)
    ptr = lambda a: a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))  # noqa: E731
    for k, p in enumerate(sets):
        for name, want in expected(q, qd, qdd, p).items():
            out = np.zeros((len(q), _WIDTH[name]))
            getattr(c, f"batch{k}_{name}")(len(q), ptr(q), ptr(qd), ptr(qdd), ptr(out))
            assert_close(out, want, f"C {name}, set {k}")
        K = np.zeros(11)
        getattr(c, f"set{k}_K")(ptr(K))
        W = np.zeros((len(q), 22))
        getattr(c, f"batch{k}_W")(len(q), ptr(q), ptr(qd), ptr(qdd), ptr(W))
        assert_close(W.reshape(-1, 2, 11) @ K, idm(q, qd, qdd, p), f"C W K, set {k}")


def test_octave_files_hold_the_model(sets):
    """No Octave here (a Debian package of ~500 MB): each function file's body is read back as the
    NumPy of its formulas (Octave's .*, .^, ./ are NumPy's *, **, /) and evaluated on the states."""
    rng = np.random.default_rng(7)
    q, qd, qdd = (rng.uniform(-3, 3, (200, 2)) for _ in range(3))
    p = sets[3]
    files = formats.files(Exportable.from_params(p), "octave")
    assert set(files) == {f"idm2r_{n}.m" for n in (*_CALLS, "K")}
    want = expected(q, qd, qdd, p)
    for name in _CALLS:
        text = str(files[f"idm2r_{name}.m"])
        assert text.startswith(f"function out = idm2r_{name}(") and text.rstrip().endswith("end")
        scope: dict[str, object] = {"q": q, "qd": qd, "qdd": qdd, "np": np}
        out = np.zeros((len(q), _WIDTH[name]))
        for line in text.splitlines()[1:]:
            code = line.split("%")[0].strip().rstrip(";")
            if not code or code.startswith(("if ", "end", "out = zeros", "n = size")) or "reshape" in code:
                continue
            target, expr = (x.strip() for x in code.split("=", 1))
            expr = re.sub(r"(\w+)\(:, (\d)\)", r"\1[:, \2 - 1]", expr)
            expr = expr.replace(".*", "*").replace(".^", "**").replace("./", "/")
            for f in ("cos", "sin", "sign"):
                expr = re.sub(rf"\b{f}\(", f"np.{f}(", expr)
            value = eval(expr, scope)
            if target.startswith("out(:, "):
                out[:, int(target[7:-1]) - 1] = value
            else:
                scope[target] = value
        assert_close(out, want[name], f"octave {name}")


def test_urdf_round_trip(sets):
    """Export, read back with --from-urdf: every parameter a URDF holds comes back to 1e-12."""
    for p in sets:
        arm = from_urdf.read(formats.files(Exportable.from_params(p), "urdf")["idm2r.urdf"])
        assert arm.offsets == (0.0, 0.0) and arm.notes == ()
        held = {n for n in Params().as_dict() if n not in ("g", "o1", "o2")}
        assert set(arm.values) == held
        for name, value in arm.values.items():
            assert value == pytest.approx(getattr(p, name), rel=1e-12, abs=1e-15), name


def _pdf_pages(pdf: bytes) -> int:
    return len(re.findall(rb"/Type\s*/Page(?!s)", pdf))


def test_sheet_is_one_page_with_the_models_numbers(sets):
    p = sets[5]
    files = formats.files(Exportable.from_params(p), "sheet")
    pdf, typ = files["idm2r-sheet.pdf"], str(files["idm2r-sheet.typ"])
    assert isinstance(pdf, bytes) and pdf.startswith(b"%PDF") and _pdf_pages(pdf) == 1
    assert b"/MediaBox [0 0 595.2" in pdf or re.search(rb"/MediaBox\s*\[0 0 595\.\d+ 841\.\d+\]", pdf)

    # Each equation read back as Python and evaluated on random states: the model's, to the sheet's digits.
    rng = np.random.default_rng(11)
    q, qd, qdd = (rng.uniform(-3, 3, (50, 2)) for _ in range(3))
    scope = {"np": np, "q": q, "qd": qd}
    parts = breakdown(q, qd, qdd, p)
    H = inertia_matrix(q, p)
    want = {
        "H_11": H[:, 0, 0], "H_12 = H_21": H[:, 0, 1], "H_22": H[:, 1, 1],
        "(C dot(theta))_1": parts["coriolis"][:, 0], "(C dot(theta))_2": parts["coriolis"][:, 1],
        "G_1": parts["gravity"][:, 0], "G_2": parts["gravity"][:, 1],
        "F_1": parts["friction"][:, 0], "F_2": parts["friction"][:, 1],
    }  # fmt: skip
    for lhs, value in want.items():
        line = next(x for x in typ.splitlines() if x.startswith(f"$ {lhs} = "))
        expr = line[len(f"$ {lhs} = ") : -2]
        expr = re.sub(r"([\d.]+) dot 10\^\((-?\d+)\)", r"\1e\2", expr)
        for typst, py in (("dot.double(theta)_", "qdd"), ("dot(theta)_", "qd"), ("theta_", "q")):
            expr = re.sub(re.escape(typst) + r"(\d)", lambda m, py=py: f"{py}[:, {int(m[1]) - 1}]", expr)
        expr = expr.replace('op("sgn")', "np.sign").replace("cos(", "np.cos(").replace("sin(", "np.sin(")
        expr = re.sub(r"(?<=[\w)\]]) (?=[\w(n])", "*", expr).replace("^", "**")
        got = eval(expr, scope)
        scale = np.abs(value).max()
        assert np.abs(got - value).max() <= 10.0 ** (1 - SIGNIFICANT) * scale, (lhs, expr)
    # Every parameter's row and every base parameter's, at the sheet's precision.
    rows = {}
    for name, text in re.findall(r"\[(\w+)\], \[\$(.+?)\$\]", typ):
        rows.setdefault(name, []).append(float(re.sub(r" dot 10\^\((-?\d+)\)", r"e\1", text)))
    from dynamics import parameter_vector

    K = dict(zip(("Ja", "zz2", "mx2", "MXa", "Ia2"), parameter_vector(p)[:5], strict=True))
    for name, value in {**p.as_dict(), **K}.items():
        assert rows[name] and all(
            v == pytest.approx(value, rel=10.0 ** (1 - SIGNIFICANT)) for v in rows[name]
        ), name


def _cli(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    """``python -m dynamics.export`` in-process (a new interpreter costs seconds of imports a call):
    its exit status, stdout and stderr."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.chdir(cwd), contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            status = main(list(args))
        except SystemExit as exc:
            status = int(exc.code or 0)
    return subprocess.CompletedProcess(args, status, out.getvalue(), err.getvalue())


def test_the_module_runs_as_a_program(tmp_path):
    r = subprocess.run(
        [sys.executable, "-m", "dynamics.export", "--format", "numpy", "--out", "out"],
        capture_output=True, text=True, cwd=tmp_path, env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"},
    )  # fmt: skip
    assert r.returncode == 0 and (tmp_path / "out" / "idm2r_model.py").exists(), r.stderr


@pytest.mark.parametrize(
    ("content", "fmt", "says"),
    [
        ({"zz9": 1.0}, "c", "unknown parameter name(s) in p.json: zz9"),
        ({"m2": "heavy"}, "numpy", "m2 in p.json must be a number, got 'heavy'"),
        ({"zz1": 1e-4}, "urdf", "the inertia of link 1 about its centre of mass"),
        ({"Ja": 0.05}, "mjcf", "MJCF needs each link's mass, centre of mass and inertia"),
        ({"zz2": 0.036**2 / 0.26}, "mjcf", "MJCF: link 2 is a point mass"),
        ({"Ja": 0.05, "m2": 0.3}, "c", "gives both Ja and m2"),
        ({"MXa": 0.1, "Ja": 1e-4}, "sheet", "H(q) is not positive definite"),
        ([1, 2], "c", "must be a JSON object"),
        ("{not json", "c", "p.json is not JSON"),
    ],
)
def test_cli_refuses_bad_parameters_in_one_line(tmp_path, content, fmt, says):
    (tmp_path / "p.json").write_text(content if isinstance(content, str) else json.dumps(content))
    r = _cli("--params", "p.json", "--format", fmt, "--out", "out", cwd=tmp_path)
    assert r.returncode == 2 and says in r.stderr, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and not (tmp_path / "out").exists()


def test_a_file_name_cannot_break_the_files_it_is_quoted_in(tmp_path, sets):
    """The source's name goes into C and XML comments, a docstring, typst: '*/', '--', quotes, newlines
    and markup are made harmless (the C still compiles, the Python imports, the XML parses)."""
    import xml.etree.ElementTree as ET

    model = Exportable.from_params(sets[0], source='evil */ #x """ -- <b>\n.json')
    assert set(model.source) <= set("abcdefghijklmnopqrstuvwxyz ._'")
    c = formats.write(model, "c", tmp_path / "c")
    result = subprocess.run(
        ["gcc", "-std=c99", "-Wall", "-Werror", "-fsyntax-only", str(c[1])], capture_output=True
    )
    assert result.returncode == 0, result.stderr
    _numpy_module(formats.write(model, "numpy", tmp_path / "n")[0], "evil_model")
    ET.fromstring(formats.files(model, "urdf")["idm2r.urdf"])
    ET.fromstring(formats.files(model, "mjcf")["idm2r.xml"])


def test_cli_says_when_it_cannot_write(tmp_path):
    (tmp_path / "taken").write_text("a file, not a folder")
    r = _cli("--format", "c", "--out", "taken", cwd=tmp_path)
    assert (
        r.returncode == 2 and r.stderr.startswith("error: cannot write") and len(r.stderr.splitlines()) == 1
    )
    r = _cli("--format", "c", cwd=tmp_path)
    assert r.returncode == 2 and "give --format and --out" in r.stderr


def test_cli_writes_and_reads_back(tmp_path):
    (tmp_path / "p.json").write_text(json.dumps({"m2": 0.3, "Fv2": 0.03}))
    r = _cli("--params", "p.json", "--format", "urdf", "--out", "out", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    r = _cli("--from-urdf", "out/idm2r.urdf", cwd=tmp_path)
    assert r.returncode == 0 and json.loads(r.stdout)["m2"] == 0.3 and json.loads(r.stdout)["Fv2"] == 0.03


def _edited(old: str, new: str, last: bool = False) -> str:
    """The double pendulum's file with the first (or last) ``old`` made ``new``."""
    text = (ROOT / "tests/data/double_pendulum.urdf").read_text()
    assert old in text
    if last:
        head, _, tail = text.rpartition(old)
        return head + new + tail
    return text.replace(old, new, 1)


@pytest.mark.parametrize(
    ("text", "says"),
    [
        ("<mujoco/>", "not a URDF file: its root element is <mujoco>"),
        ("<robot", "not a URDF file: the XML does not parse"),
        (_edited('xyz="1 0 0" />', 'xyz="0 1 0" />', last=True), "not parallel"),  # joint 2's axis
        (
            _edited(
                'type="revolute">\n    <origin\n      xyz="0.023',
                'type="prismatic">\n    <origin\n      xyz="0.023',
            ),
            "joint joint2 is prismatic",
        ),
        (
            _edited("0.0086107 2.1727E-06 0.036012", "0.0086107 0.02 0.036012"),
            "off the line from joint 1 to joint 2",
        ),
        (_edited('value="0.26703"', 'value="-1"'), "link link1's mass is -1 kg"),
    ],
)
def test_from_urdf_refuses_what_is_not_a_planar_2r_chain(tmp_path, text, says):
    (tmp_path / "arm.urdf").write_text(text)
    r = _cli("--from-urdf", "arm.urdf", cwd=tmp_path)
    assert r.returncode == 2 and says in r.stderr, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
