"""Bad input, drawn systematically (hypothesis): malformed scenes (every section of shipped
scenes with open boundaries, gauges, motion and conditions), malformed study configurations and
malformed command lines for every subcommand. A scene either loads or is refused with a
SceneError that names its file; a command line with a fault exits with status 2 and a last line
that names the fault, prints no traceback and writes nothing.

The default suite draws a few hundred examples; `pytest -m slow tests/integration/test_bad_input_fuzz.py`
draws ten times as many."""

import copy
import math
import tempfile
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sphcore.cli import main
from sphcore.config.scene import SceneError, load_scene
from sphcore.study.layout import load_config

from ..conftest import ROOT, SCENES

# scenes that between them hold every section: open boundaries (series, calculated, absorbing
# surfaces), gauges of each type, motion, mixed boundary conditions, shifting, an initial flow
BASES = ["channel_obstacle_2d", "wavemaker_2d", "taylor_green_2d", "cylinder_schafer_turek_2d", "dambreak_3d", "poiseuille_open_2d"]
RAW = {name: yaml.safe_load((SCENES / f"{name}.yaml").read_text(encoding="utf-8")) for name in BASES}
STUDY = yaml.safe_load((ROOT / "config" / "config.yaml").read_text(encoding="utf-8"))

BAD_VALUES = st.one_of(
    st.sampled_from([math.nan, math.inf, -math.inf, -1.0, 0.0, -1, 0, 1e300, -1e300, 10**20, "", "x", True, False, None, [], {}]),
    st.text(max_size=4),
    st.integers(-(10**6), 10**6),
    st.floats(allow_nan=True, allow_infinity=True),
    st.lists(st.one_of(st.integers(-5, 5), st.floats(-10, 10), st.text(max_size=2)), max_size=4),
    st.dictionaries(st.text(max_size=3), st.integers(-3, 3), max_size=2),
)


def key_paths(node, path=()):
    """Every key path of a YAML tree, inner nodes included."""
    out = [path]
    if isinstance(node, dict):
        for k, v in node.items():
            out += key_paths(v, (*path, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += key_paths(v, (*path, i))
    return out


@st.composite
def mutated(draw, base):
    """A copy of `base` with one to three faults: a value replaced by a wrong one, a key
    removed, or an unknown key added."""
    data = copy.deepcopy(base)
    for _ in range(draw(st.integers(1, 3))):
        paths = [p for p in key_paths(data) if p]
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent = data
        for k in path[:-1]:
            parent = parent[k]
        op = draw(st.sampled_from(["replace", "remove", "add"]))
        if op == "replace":
            parent[path[-1]] = draw(BAD_VALUES)
        elif op == "remove":
            del parent[path[-1]]
        else:
            node = parent[path[-1]]
            if isinstance(node, dict):
                node[draw(st.sampled_from(["bogus", "Dp", "tmax2", "mk "]))] = draw(BAD_VALUES)
            else:
                parent[path[-1]] = draw(BAD_VALUES)
    return data


def as_yaml(data) -> str:
    return yaml.safe_dump(data, sort_keys=False, allow_unicode=True)


FEW = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
MANY = settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def numbers(node):
    """Every number of a YAML tree."""
    if isinstance(node, bool):
        return []
    if isinstance(node, int | float):
        return [node]
    items = node.values() if isinstance(node, dict) else node if isinstance(node, list) else ()
    return [x for v in items for x in numbers(v)]


def check_refused(data, name, load, error, raw=lambda loaded: loaded):
    """Written as `name` and loaded: refused with an `error` whose message starts with the file
    and is one line, or loaded with nothing but finite numbers (in raw(loaded))."""
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / name
        path.write_text(as_yaml(data))
        try:
            loaded = load(path)
        except error as e:
            assert str(e).startswith(str(path)) and "\n" not in str(e).strip(), str(e)
            return
        assert all(math.isfinite(x) for x in numbers(raw(loaded))), "a NaN or infinity got through"


def check_scene(data):
    check_refused(data, "scene.yaml", load_scene, SceneError, lambda scene: scene.raw)


def check_study(data):
    check_refused(data, "config.yaml", load_config, ValueError)


@pytest.mark.parametrize("base", BASES)
@FEW
@given(data=st.data())
def test_a_malformed_scene_is_refused_naming_its_file(base, data):
    check_scene(data.draw(mutated(RAW[base])))


@pytest.mark.slow
@pytest.mark.parametrize("base", BASES)
@MANY
@given(data=st.data())
def test_many_malformed_scenes_are_refused_naming_their_file(base, data):
    check_scene(data.draw(mutated(RAW[base])))


@FEW
@given(data=st.data())
def test_a_malformed_study_configuration_is_refused_naming_its_file(data):
    check_study(data.draw(mutated(STUDY)))


@pytest.mark.slow
@MANY
@given(data=st.data())
def test_many_malformed_study_configurations_are_refused_naming_their_file(data):
    check_study(data.draw(mutated(STUDY)))


# Command lines: each subcommand's valid line (over the files made by `workspace`), and the
# faults one of its arguments can take: (argument index or option, bad value, what the last
# line must name). {d} is the workspace, {scene} a shipped scene.
DB = str(SCENES / "dambreak_2d.yaml")
VALID = {
    "run": [
        "run",
        DB,
        "--out",
        "{d}/new",
        "--dp",
        "0.05",
        "--threads",
        "1",
        "--quiet",
        "--set",
        "time.tmax=0.001",
        "--set",
        "time.output_interval=0.001",
    ],  # fmt: skip
    "init-from": ["init-from", "{d}/src.nc", "--scene", DB, "--out", "{d}/new/state.nc", "--dp", "0.05", "--kc-limit", "0.2"],
    "normals": ["normals", DB, "--out", "{d}/new", "--dp", "0.05", "--no-picture"],
    "info": ["info", "{d}/src.nc"],
    "analyse": ["analyse", "{d}", "--config", "{d}/config.yaml"],
}
NUMBERS = ["nan", "inf", "-inf", "-1", "0", "abc", "1e400", "", "1,5"]
FILES = ["{d}/missing", "{d}/folder", "{d}/binary", "{d}/empty", "{d}/list.yaml", "{d}/text.nc"]
OPTIONS = {
    "run": {"--dp": NUMBERS, "--threads": ["0", "-3", "1.5", "x", ""], "--time-origin": ["nan", "abc"], "--initial": FILES},
    "init-from": {"--dp": NUMBERS, "--kc-limit": ["nan", "abc", "-inf"], "--time": ["nan", "abc"], "--threads": ["0", "x"]},
    "normals": {"--dp": NUMBERS},
    "info": {},
    "analyse": {"--config": FILES},
}
POSITIONAL = {"run": FILES, "init-from": FILES, "normals": FILES, "info": FILES, "analyse": ["{d}/binary", "{d}/missing"]}
SETS = ["nokey", "time.tmax=", "time.tmax=nan", "time.tmax=.inf", "unknown.key=1", "geometry[99].min=[1, 2]", "fluid.rho0=-1", "=1"]


def workspace(d: Path):
    """The files the command lines point at: a state.nc to start from, a study configuration, and
    the bad ones (a folder, a binary, an empty file, a YAML list, text named .nc, an existing file
    where a directory is written)."""
    from sphcore.config.scene import load_scene as load
    from sphcore.prepare.model import fresh_state
    from sphcore.run.stepper import make_stepper

    global SOURCE
    if SOURCE is None:  # one small state file for every example
        from sphcore.run.files import RunFiles, file_attrs
        from sphcore.run.monitors import measure

        sc = load(DB, ["output.vtk=false"], dp=0.05)
        state = fresh_state(sc)
        s = make_stepper(sc, state)
        s.sync()
        out = Path(tempfile.mkdtemp()) / "src"
        files = RunFiles(out, s.model, state, file_attrs(s.model, state, {}))
        files.write(0.0, state, measure(state, s.cells, s.model, 0.0, 0))
        files.close(True, {})
        SOURCE = (out / "state.nc").read_bytes()
    (d / "src.nc").write_bytes(SOURCE)
    (d / "config.yaml").write_text((ROOT / "config" / "config.yaml").read_text(encoding="utf-8"))
    (d / "folder").mkdir()
    (d / "binary").write_bytes(bytes(range(256)) * 4)
    (d / "empty").write_text("")
    (d / "list.yaml").write_text("- 1\n- 2\n")
    (d / "text.nc").write_text("not netCDF\n")
    (d / "afile").write_text("a file where a directory would be written\n")


SOURCE = None


@st.composite
def faulty_command(draw):
    """(argv, what the last line must name): a subcommand's valid line with one fault."""
    cmd = draw(st.sampled_from(sorted(VALID)))
    argv = list(VALID[cmd])
    kinds = ["positional", "unknown"] + (["option"] if OPTIONS[cmd] else [])
    kinds += ["set", "out_file"] if cmd in ("run", "init-from", "normals") else []
    kind = draw(st.sampled_from(kinds))
    if kind == "positional":
        bad = draw(st.sampled_from(POSITIONAL[cmd]))
        argv[1] = bad
        return argv, Path(bad).name
    if kind == "unknown":
        return argv + ["--frobnicate"], "--frobnicate"
    if kind == "set":
        bad = draw(st.sampled_from(SETS))
        return argv + ["--set", bad], bad.split("=")[0].split("[")[0].split(".")[-1] or "--set"
    if kind == "out_file":
        i = argv.index("--out") + 1
        argv[i] = "{d}/afile" + ("/state.nc" if cmd == "init-from" else "")
        return argv, "afile"
    opt = draw(st.sampled_from(sorted(OPTIONS[cmd])))
    bad = draw(st.sampled_from(OPTIONS[cmd][opt]))
    if opt in argv:
        argv[argv.index(opt) + 1] = bad
    else:
        argv += [opt, bad]
    if opt == "--time-origin":
        argv += ["--initial", "{d}/src.nc"]
    return argv, Path(bad).name if opt in ("--initial", "--config") else opt


def check_command(argv, names, capsys):
    with tempfile.TemporaryDirectory() as d:
        d = Path(d)
        workspace(d)
        before = sorted(p.relative_to(d) for p in d.rglob("*"))
        args = [a.format(d=d) for a in argv]
        try:
            code = main(args)
        except SystemExit as e:  # argparse's refusals
            code = e.code
        out = capsys.readouterr()
        err = out.err.strip().splitlines()
        assert code == 2, (args, code, out.out[-500:], err[-3:])
        assert "Traceback" not in out.err, (args, err)
        key = names.lstrip("-").replace("-", "_")
        assert err and (names in err[-1] or key in err[-1]), (args, names, err[-1:])
        assert sorted(p.relative_to(d) for p in d.rglob("*")) == before, args  # nothing written


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(case=faulty_command())
def test_a_faulty_command_line_is_refused_in_one_line(case, capsys):
    check_command(*case, capsys)


@pytest.mark.slow
@settings(max_examples=1500, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(case=faulty_command())
def test_many_faulty_command_lines_are_refused_in_one_line(case, capsys):
    check_command(*case, capsys)
