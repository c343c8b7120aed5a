import pytest

from heli_cosim.cli.cosim import main
from heli_cosim.connections import build_connections, load_side, output_columns
from heli_cosim.errors import MissingVariablesError
from heli_cosim.setup import prepare

from fakes import controller_variables, plant_variables, write_md


def test_connect_by_name(sides):
    c, p = sides
    conns = build_connections(c, p)
    assert conns.missing == []
    to_c = [(a.name, b.name) for a, b in conns.to_controller]
    assert len(to_c) == 18 and all(a == b for a, b in to_c)
    assert {b.name for _, b in conns.to_controller} >= {"p_x", "R_23", "omega_z", "v_y"}
    assert [a.name for a, _ in conns.to_plant] == ["T_m", "T_t", "a_s", "b_s"]
    assert [v.name for v in conns.unconnected_controller_inputs][:3] == ["p_ref_x", "p_ref_y", "p_ref_z"]
    assert len(conns.unconnected_controller_inputs) == 9
    assert [v.name for v in conns.unconnected_plant_inputs] == [
        "F_ext_x", "F_ext_y", "F_ext_z", "tau_ext_x", "tau_ext_y", "tau_ext_z"
    ]
    rep = conns.report()
    assert "p_ref_x" in rep and "F_ext_x" in rep and "tau_ext_z" in rep


def test_value_references_follow_names(sides):
    c, p = sides
    conns = build_connections(c, p)
    for a, b in conns.to_controller + conns.to_plant:
        assert a.name == b.name
        assert a.causality == "output" and b.causality == "input"


def test_columns_t_then_outputs(sides):
    cols = output_columns(*sides)
    assert cols[0] == "t" and "e_R_norm" in cols and "mass" in cols and "p_x" in cols
    assert len(cols) == len(set(cols))


def _plant(tmp_path, drop):
    return load_side(
        write_md(tmp_path / "bad" / "modelDescription.xml", "heli_plant", plant_variables(drop=drop)), "plant"
    )


def test_missing_feedback_is_refused_with_names(tmp_path, sides):
    c, _ = sides
    bad = _plant(tmp_path, drop=("omega_y", "R_23"))
    with pytest.raises(MissingVariablesError) as ei:
        prepare(c, bad)
    msg = str(ei.value)
    assert "omega_y" in msg and "R_23" in msg and "p_x" not in msg
    assert ei.value.exit_code == 2
    assert {(r, n) for r, n, _ in ei.value.missing} == {("controller", "omega_y"), ("controller", "R_23")}


def test_missing_actuator_input_is_refused(tmp_path, sides):
    c, _ = sides
    bad = _plant(tmp_path, drop=("b_s",))
    with pytest.raises(MissingVariablesError, match="b_s"):
        prepare(c, bad)


def test_controller_without_actuator_output(tmp_path, sides):
    _, p = sides
    cvars = [v for v in controller_variables() if v[0] != "T_t"]
    c = load_side(write_md(tmp_path / "c2" / "modelDescription.xml", "heli_controller", cvars), "controller")
    with pytest.raises(MissingVariablesError, match="T_t"):
        prepare(c, p)


def test_reference_inputs_are_not_required(tmp_path, sides):
    _, p = sides
    cvars = [v for v in controller_variables() if not v[0].startswith(("p_ref", "v_ref", "a_ref"))]
    c = load_side(write_md(tmp_path / "c3" / "modelDescription.xml", "heli_controller", cvars), "controller")
    prepare(c, p)  # no error


def test_cli_exit_code_2_names_missing(tmp_path, md_files, capsys):
    c, _ = md_files
    bad = write_md(tmp_path / "bad2" / "modelDescription.xml", "heli_plant", plant_variables(drop=("v_z",)))
    rc = main(["--controller", c, "--plant", bad, "--out", str(tmp_path / "out"), "--quiet"])
    assert rc == 2
    err = capsys.readouterr().err
    assert "v_z" in err and "missing" in err


def test_cli_unknown_parameter_exit_2(tmp_path, md_files, capsys):
    c, p = md_files
    rc = main(["--controller", c, "--plant", p, "--set", "nonsense=1", "--quiet"])
    assert rc == 2
    assert "nonsense" in capsys.readouterr().err
