import pytest

from heli_cosim.connections import build_connections
from heli_cosim.errors import ParameterError
from heli_cosim.fmpy_instance import Fmi2Instance
from heli_cosim.fmu_log import FmuLog
from heli_cosim.parameters import apply_assignments, parse_set, resolve_parameters


def test_parse_plain_and_prefixed():
    specs = parse_set(["m=8", "plant.m=7.5", "controller.k_p = 2", "reference=2"])
    assert [(s.target, s.name, s.raw) for s in specs] == [
        (None, "m", "8"),
        ("plant", "m", "7.5"),
        ("controller", "k_p", "2"),
        (None, "reference", "2"),
    ]


def test_parse_dict_and_value_with_equals():
    specs = parse_set({"plant.mass_drop_fraction": 0.3})
    assert (specs[0].target, specs[0].name, specs[0].raw) == ("plant", "mass_drop_fraction", "0.3")
    assert parse_set(["x=a=b"])[0].raw == "a=b"
    assert parse_set(None) == []


@pytest.mark.parametrize("bad", ["m", "=3", "m=", "plant.=1"])
def test_parse_rejects(bad):
    with pytest.raises(ParameterError):
        parse_set([bad])


def _resolve(sides, items):
    c, p = sides
    return resolve_parameters(parse_set(items), c, p, build_connections(c, p))


def test_unprefixed_name_in_both_sets_both_and_says_so(sides):
    a, notes = _resolve(sides, ["m=8"])
    assert sorted(x.role for x in a) == ["controller", "plant"]
    assert all(x.value == 8.0 and isinstance(x.value, float) for x in a)
    assert len(notes) == 1 and "both" in notes[0] and "plant.m" in notes[0]


def test_prefix_targets_one(sides):
    a, notes = _resolve(sides, ["plant.m=8", "controller.m=9"])
    assert [(x.role, x.value) for x in a] == [("plant", 8.0), ("controller", 9.0)]
    assert notes == []


def test_parameter_found_in_its_own_fmu(sides):
    a, _ = _resolve(sides, ["mass_drop_fraction=0.3", "k_p=2"])
    assert [(x.role, x.var.name) for x in a] == [("plant", "mass_drop_fraction"), ("controller", "k_p")]


def test_unknown_name_is_named(sides):
    with pytest.raises(ParameterError, match="unknown parameter 'bogus_gain'"):
        _resolve(sides, ["k_p=1", "bogus_gain=3"])
    with pytest.raises(ParameterError, match="mass_drop_fraction"):
        _resolve(sides, ["controller.mass_drop_fraction=0.1"])


def test_integer_parameter(sides):
    a, _ = _resolve(sides, ["reference=2"])
    assert a[0].value == 2 and isinstance(a[0].value, int)
    with pytest.raises(ParameterError, match="reference"):
        _resolve(sides, ["reference=1.5"])
    with pytest.raises(ParameterError, match="k_p"):
        _resolve(sides, ["k_p=fast"])


def test_integers_outside_32_bits_are_refused_not_wrapped(sides):
    # 4294967298 = 2**32 + 2 would reach the FMU as 2 through ctypes.
    for raw in ["4294967298", "2147483648", "-2147483649", "1e10", "inf"]:
        with pytest.raises(ParameterError, match="'reference'"):
            _resolve(sides, [f"reference={raw}"])
    a, _ = _resolve(sides, ["reference=2e0"])
    assert a[0].value == 2


def test_connected_input_cannot_be_set_but_unconnected_can(sides):
    with pytest.raises(ParameterError, match="connected"):
        _resolve(sides, ["T_m=3"])
    a, _ = _resolve(sides, ["F_ext_z=5", "p_ref_x=1"])
    assert [(x.role, x.var.name) for x in a] == [("plant", "F_ext_z"), ("controller", "p_ref_x")]
    with pytest.raises(ParameterError, match="output"):
        _resolve(sides, ["e_R_norm=0"])


class Sink:
    def __init__(self):
        self.calls = []

    def setReal(self, vrs, vals):
        self.calls.append(("setReal", vrs, vals))

    def setInteger(self, vrs, vals):
        self.calls.append(("setInteger", vrs, vals))


def test_apply_groups_by_type(sides):
    c, _ = sides
    a, _ = _resolve(sides, ["controller.m=8", "reference=2", "k_p=3"])
    sink = Sink()
    apply_assignments(Fmi2Instance(sink, "controller"), a)
    vr = {v.name: v.valueReference for v in c.md.modelVariables}
    assert sink.calls == [
        ("setReal", [vr["m"], vr["k_p"]], [8.0, 3.0]),
        ("setInteger", [vr["reference"]], [2]),
    ]


class Refusing(Sink):
    """Refuses every integer as an FMU does with fmi2Error (fmpy raises)."""

    def setInteger(self, vrs, vals):
        raise RuntimeError("fmi2SetInteger failed with status 3 (error).")


def test_a_value_the_fmu_refuses_is_a_parameter_error_naming_it(sides):
    a, _ = _resolve(sides, ["controller.m=8", "reference=7"])
    with pytest.raises(ParameterError, match=r"the controller FMU refused reference \(Integer\): fmi2SetInteger"):
        apply_assignments(Fmi2Instance(Refusing(), "controller"), [x for x in a if x.role == "controller"])


class Explaining(Sink):
    """Logs its reason with status error, then refuses, as the FMUs do."""

    def __init__(self, log):
        super().__init__()
        self.log = log

    def setInteger(self, vrs, vals):
        FmuLog._route(self.log.env, 3, b"fmi2SetInteger: value 7 for 'reference' (vr 50) is outside [0, 2]")
        raise RuntimeError("fmi2SetInteger failed with status 3 (error).")


def test_the_error_of_a_refused_value_is_the_fmus_own_reason(sides):
    a, _ = _resolve(sides, ["reference=7"])
    log = FmuLog(echo=False)
    try:
        with pytest.raises(ParameterError) as e:
            apply_assignments(Fmi2Instance(Explaining(log), "controller"), a)
    finally:
        log.close()
    assert str(e.value) == (
        "the controller FMU refused reference (Integer): fmi2SetInteger: value 7 for 'reference' (vr 50) "
        "is outside [0, 2]"
    )
