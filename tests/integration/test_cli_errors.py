"""Bad input never ends in a traceback: every command x bad argument or bad file exits with
status 2 and one line that names the file or the option, before anything is written."""

import pytest

from sphcore.cli import main

from ..conftest import SCENES

DB = str(SCENES / "dambreak_2d.yaml")


@pytest.fixture
def files(tmp_path):
    """A directory with the bad files the cases point at."""
    (tmp_path / "not.nc").write_text("this is not netCDF\n")
    (tmp_path / "bad_key.yaml").write_text((SCENES / "dambreak_2d.yaml").read_text(encoding="utf-8") + "\nbogus_key: 1\n")
    walls_free = (SCENES / "hydrostatic_tank_2d.yaml").read_text(encoding="utf-8").split("geometry:")[0] + (
        "geometry:\n  - {type: box, role: fluid, mk: 0, min: [0.0, 0.0], max: [2.0, 0.9]}\ntime: {tmax: 0.1}\n"
    )
    (tmp_path / "no_walls.yaml").write_text(walls_free)
    (tmp_path / "empty_run").mkdir()
    return tmp_path


# (argv with {d} for the files' directory, what the message must name)
CASES = [
    (["run", "{d}/missing.yaml", "--out", "{d}/o"], "missing.yaml"),
    (["run", "{d}/bad_key.yaml", "--out", "{d}/o"], "bogus_key"),
    (["run", DB, "--out", "{d}/o", "--threads", "0"], "--threads"),
    (["run", DB, "--out", "{d}/o", "--dp", "-1"], "dp"),
    (["run", DB, "--out", "{d}/o", "--set", "time.tmax"], "time.tmax"),
    (["run", DB, "--out", "{d}/o", "--set", "time.bogus=1"], "'bogus'"),
    (["run", DB], "--out"),
    (["run", "--resume", "{d}/empty_run"], "checkpoint"),
    (["run", DB, "--out", "{d}/o", "--initial", "{d}/missing.nc"], "missing.nc"),
    (["run", DB, "--out", "{d}/o", "--initial", "{d}/not.nc"], "not.nc"),
    (["init-from", "{d}/missing.nc", "--scene", DB, "--out", "{d}/o/state.nc"], "missing.nc"),
    (["init-from", "{d}/not.nc", "--scene", DB, "--out", "{d}/o/state.nc"], "not.nc"),
    (["init-from", "{d}/not.nc", "--scene", DB, "--out", "{d}/o/state.txt"], "--out"),
    (["init-from", "{d}/not.nc", "--scene", "{d}/missing.yaml", "--out", "{d}/o/state.nc"], "missing.yaml"),
    (["init-from", "{d}/not.nc", "--scene", DB, "--out", "{d}/o/state.nc", "--threads", "-2"], "--threads"),
    (["normals", "{d}/missing.yaml", "--out", "{d}/o"], "missing.yaml"),
    (["normals", "{d}/no_walls.yaml", "--out", "{d}/o"], "no boundary particles"),
    (["info", "{d}/missing.nc"], "missing.nc"),
    (["info", "{d}/not.nc"], "not.nc"),
    (["bogus"], "bogus"),
]


@pytest.mark.parametrize("argv, names", CASES, ids=[" ".join(c[0][:1] + c[0][-2:]) for c in CASES])
def test_bad_input_is_one_clear_line(files, capsys, argv, names):
    before = sorted(p.relative_to(files) for p in files.rglob("*"))
    try:
        code = main([a.format(d=files) for a in argv])
    except SystemExit as e:  # argparse's own refusals
        code = e.code
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2, (code, err)
    last = err[-1]
    assert "Traceback" not in "\n".join(err) and names in last, err
    assert sorted(p.relative_to(files) for p in files.rglob("*")) == before  # nothing written
